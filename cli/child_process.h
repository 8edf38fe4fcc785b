#pragma once
// Running this program again as a child, with its standard error on a pipe: how `fdtess batch`
// isolates each input, so that one that crashes or runs out of memory ends only its own process.
#include <sys/types.h>

#include <string>
#include <vector>

namespace fdtess::cli {

// The path of the running executable, for running it again.
std::string own_executable();

struct Child {
  pid_t pid = -1;
  int stderr_fd = -1;  // read end of the child's standard error; EOF when it exits
};

// Starts `program` with `arguments` (argv[1..]), standard input and output on /dev/null and
// standard error on a pipe. The child has its own process group, so a Ctrl-C at the terminal
// reaches only the parent, which decides what to tell its children; it gets SIGTERM if the
// parent dies. Throws OutputError (naming errno) if it cannot be started.
Child spawn_child(const std::string& program, const std::vector<std::string>& arguments);

// Waits for the child to end. Returns its exit code, or 128 + the signal that ended it.
int wait_child(pid_t pid, int* signal = nullptr);

}  // namespace fdtess::cli
