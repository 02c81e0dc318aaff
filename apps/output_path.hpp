#pragma once
// Every command checks where it will write before it does any work: run
// renames OUT.tmp-PID over OUT, and the folder writers replace OUT, so a wrong
// OUT would otherwise destroy an input or fail only after the work is done
// (docs/reliability.md).
#include <string>
#include <vector>

namespace millsim::apps {

enum class OutputKind { File, Folder };

// Throws InputError "OPTION PATH: why" when OUT is empty, is the same file as
// one of `inputs` (device and inode), exists but is not a regular file (a
// Folder output: not a folder), holds one of the inputs (Folder), or lies in a
// folder that is missing or not writable. Empty entries of `inputs` are skipped.
void check_output_path(const std::string& option, const std::string& out, const std::vector<std::string>& inputs,
                       OutputKind kind = OutputKind::File);

}  // namespace millsim::apps
