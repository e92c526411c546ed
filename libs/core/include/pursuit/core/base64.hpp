#pragma once
// Base64 (RFC 4648, with padding) for binary payloads inside JSON answers, e.g. the PNG frames of
// a traced episode.

#include <cstdint>
#include <string>
#include <vector>

namespace pursuit::core {

std::string Base64Encode(const std::vector<uint8_t>& bytes);
// Skips characters outside the alphabet (line breaks) and stops at padding.
std::vector<uint8_t> Base64Decode(const std::string& text);

}  // namespace pursuit::core
