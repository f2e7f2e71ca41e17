#pragma once
// The message a call throws, for the tests of what errors say.
#include <exception>
#include <string>

namespace uavplan::test {

/// The what() of the std::exception `fn` throws, or "" if it throws none.
template <class F>
std::string error_of(F&& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace uavplan::test
