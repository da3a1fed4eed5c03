// Sha256 (io/Sha256.h) against the test vectors of FIPS 180-2, appendix B
// (one block, two blocks, a million 'a'), and the empty message.
#include "io/Sha256.h"

#include <gtest/gtest.h>

#include <string>

using amt::sha256Hex;

TEST(Sha256, Fips180_2Vectors) {
    EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, BytesNotText) {
    // A NUL and a CR are bytes of the file like any other.
    EXPECT_NE(sha256Hex(std::string("a\0b", 3)), sha256Hex("a"));
    EXPECT_NE(sha256Hex("a\r\n"), sha256Hex("a\n"));
    EXPECT_EQ(sha256Hex(std::string("a\0b", 3)).size(), 64u);
}
