// Errors for bad input: every message names the file and line it comes from.
#pragma once

#include <stdexcept>
#include <string>

namespace tt {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tt
