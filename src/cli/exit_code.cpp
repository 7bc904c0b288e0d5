#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "reorient/error.hpp"

namespace reorient::cli {

int exit_code_of(const std::string& program, const std::function<int()>& run) {
  try {
    return run();
  } catch (const InputError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const InvalidArgument& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << program << ": internal error: " << e.what() << "\n";
    return kFailure;
  }
}

}  // namespace reorient::cli
