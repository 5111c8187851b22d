// Where and as whom the submitted build runs (issue 16). It is hostile: a student's stage is
// compiled into it and can do anything its user can. So it runs in a folder of its own (its
// working directory, HOME and TMPDIR), never the grader's; and a grader running as root runs it
// as an unprivileged user (nobody by default) without supplementary groups, in a folder only that
// user may enter, holding a copy of the one scene it traces, while the grader's own files stay in
// folders only root may enter. A grader that is not root has no privilege to drop: the
// submission runs as the grader's user and can read what that user can.
#pragma once
#include <sys/types.h>

#include <filesystem>
#include <string>

namespace pt::grade {

struct RunAs {
  bool drop = false;  // setgid/setuid to uid and gid before exec (the grader is root)
  uid_t uid = 0;
  gid_t gid = 0;
  std::string name;  // how messages name the user
};
// The user the submission runs as: `user` (a name or a number; "" is nobody, 65534 if there is
// no such name) when this process is root, else this process's own user (drop false). An
// unknown user is an InputError naming --run-as.
RunAs run_as_user(const std::string& user);

// Why `user` cannot reach `path` (pass through every folder above it, and read it; run it too
// when `run`), or "" when it can. Reads the mode bits; a grader that drops nothing is never
// refused.
std::string unreachable(const std::filesystem::path& path, const RunAs& user, bool run);

// A new folder `dir` only `user` may enter (mode 0700, owned by it).
void make_private_folder(const std::string& dir, const RunAs& user);

// Copies the scene file `scene` into `dir` as `name`.json, with the mesh and texture files it
// names by a relative path inside its own folder (so the submission reads the scene it traces
// and nothing else of the scene's folder); the copy's path.
std::string stage_scene(const std::filesystem::path& scene, const std::string& dir,
                        const std::string& name);

}  // namespace pt::grade
