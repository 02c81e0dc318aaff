#include "output_path.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace millsim::apps {

void check_output_path(const std::string& option, const std::string& out, const std::vector<std::string>& inputs,
                       OutputKind kind) {
  const std::string name = option + " " + (out.empty() ? "''" : out);
  if (out.empty()) throw InputError(option + " '': empty path");
  std::error_code ec;
  const fs::file_status st = fs::status(out, ec);
  const bool exists = !ec && fs::exists(st);
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    std::error_code e2;
    // By device and inode, so links and other spellings of the same file are caught.
    if (exists && fs::equivalent(out, in, e2) && !e2) throw InputError(name + ": is the input " + in + "; not overwriting it");
    if (kind == OutputKind::Folder && exists && fs::is_directory(st)) {
      // The folder is replaced as a whole, so an input inside it would be deleted.
      const fs::path o = fs::weakly_canonical(out, e2), i = fs::weakly_canonical(in, e2);
      const auto rel = i.lexically_relative(o);
      if (!e2 && !rel.empty() && *rel.begin() != "..")
        throw InputError(name + ": holds the input " + in + "; not replacing it");
    }
  }
  if (exists) {
    if (kind == OutputKind::File && !fs::is_regular_file(st))
      throw InputError(name + ": exists and is not a regular file" + (fs::is_directory(st) ? " (a folder)" : ""));
    if (kind == OutputKind::Folder && !fs::is_directory(st)) throw InputError(name + ": exists and is not a folder");
  }
  fs::path dir = fs::path(out).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec)) throw InputError(name + ": folder " + dir.string() + " does not exist");
  // The temporary file and the rename both need write access to the folder.
  if (::access(dir.c_str(), W_OK) != 0) throw InputError(name + ": folder " + dir.string() + " is not writable");
}

}  // namespace millsim::apps
