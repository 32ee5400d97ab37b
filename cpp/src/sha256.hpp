// SHA-256 (FIPS 180-4), private to the core: the schedule's id is the digest of its file
// text (schedule.hpp), so `sha256sum walk.json` names the schedule an interchange file
// came from without another dependency.
#pragma once

#include <string>

namespace monaca::detail {

/// The SHA-256 digest of `data` as 64 lowercase hexadecimal digits.
std::string sha256_hex(const std::string& data);

}  // namespace monaca::detail
