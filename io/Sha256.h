/** @file
Sha256: the SHA-256 digest (FIPS 180-4) of a byte string, through OpenSSL's
EVP interface — what summary.json records of the scenario file it ran. */
#pragma once

#include <string>

namespace amt {

/** Lower-case hex SHA-256 of `bytes` (64 characters). @throws std::runtime_error if OpenSSL fails */
std::string sha256Hex(const std::string& bytes);

}  // namespace amt
