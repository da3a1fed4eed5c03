#include "io/Sha256.h"

#include <openssl/evp.h>

#include <memory>
#include <stdexcept>

namespace amt {

std::string sha256Hex(const std::string& bytes) {
    const std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1 ||
        EVP_DigestUpdate(ctx.get(), bytes.data(), bytes.size()) != 1 || EVP_DigestFinal_ex(ctx.get(), md, &n) != 1)
        throw std::runtime_error("SHA-256: OpenSSL digest failed");
    static const char* hex = "0123456789abcdef";
    std::string s;
    for (unsigned int i = 0; i < n; ++i) s += {hex[md[i] >> 4], hex[md[i] & 15]};
    return s;
}

}  // namespace amt
