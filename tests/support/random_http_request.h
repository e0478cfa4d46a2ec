// Random HTTP requests for robustness checks: request lines with valid and
// invalid methods, paths and versions, headers (lengths that lie, chunked
// bodies, 100-continue, binary lines), bodies of random bytes, some cut short.
#pragma once

#include <random>
#include <string>

namespace motion::testing_support {

std::string random_http_request(std::mt19937_64& rng);

}  // namespace motion::testing_support
