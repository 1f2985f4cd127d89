#pragma once

// The SHA-256 digest that manifest.json records of the resolved scenario (OpenSSL's libcrypto).

#include <string>

namespace ecaif::bench {

// Returns the SHA-256 of `text` in lowercase hex.
std::string Sha256Hex(const std::string& text);

}  // namespace ecaif::bench
