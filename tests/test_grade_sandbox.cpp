// The submitted build runs sandboxed (issue 16): in a folder of its own, every process it starts
// ended with it, and, when the grader is root, as an unprivileged user who cannot read the
// hidden scenes or the grader's files. Each submission is a shell script that does something a
// hostile build might, then runs the real pipetrace so that its trace is good.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include "cli_helpers.h"
#include "grade/run.h"
#include "scene/scene.h"

using namespace pt::grade;

namespace {

const char* kTriangle = R"({"pipetrace": 1, "image": {"width": 8, "height": 8},
  "objects": [{"vertices": [[-1, -1, 3], [0, 1, 3], [1, -1, 3]], "faces": [[0, 1, 2]]}]})";

void put(const std::string& path, const std::string& text, mode_t mode = 0644) {
  std::ofstream(path, std::ios::binary) << text;
  ::chmod(path.c_str(), mode);
}

// A folder the submission may write into whichever user it runs as: what it reports goes there.
std::string open_folder(const Scratch& s) {
  const std::string dir = s / "open";
  fs::create_directories(dir);
  ::chmod(dir.c_str(), 0777);
  return dir;
}

// Grades the script `body` (then the real pipetrace on its arguments) on the one-triangle scene.
std::vector<SceneResult> grade_body(const Scratch& s, const std::string& body, double timeout = 60,
                                    const std::string& hidden = "") {
  fs::create_directories(s / "scenes");
  put(s / "scenes/one.json", kTriangle);
  const std::string script = s / "submission.sh";
  put(script, "#!/bin/sh\n" + body + "\nexec " + quote(kBinary) + " \"$@\"\n", 0755);
  BinaryOptions o;
  o.scenes = s / "scenes", o.hidden = hidden, o.binary = script, o.timeout = timeout,
  o.work = s.str();
  return grade_binary(o);
}

// Is any process running whose command line holds `token`?
bool running(const std::string& token) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    std::string cmd = slurp((e.path() / "cmdline").string());
    for (char& c : cmd) c = c ? c : ' ';
    if (cmd.find(token) != std::string::npos && e.path().filename() != std::to_string(::getpid()))
      return true;
  }
  return false;
}

// What grade_binary refuses `o` with (an InputError), or "".
std::string refusal(const BinaryOptions& o) {
  try {
    grade_binary(o);
  } catch (const pt::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE(
    "grade: the submitted build runs in a folder of its own, not the grader's working folder") {
  Scratch s("grade-sandbox-cwd");
  const std::string open = open_folder(s);
  const fs::path here = fs::current_path() / "left-by-the-submission.txt";
  fs::remove(here);
  const auto r =
      grade_body(s, "echo hi > left-by-the-submission.txt\npwd > " + quote(open + "/pwd.txt") +
                        "\necho \"$HOME\" > " + quote(open + "/home.txt"));
  REQUIRE(r.size() == 1);
  CHECK(r[0].first == "");
  CHECK_FALSE(fs::exists(here));
  fs::remove(here);
  // Its folder is in the grader's scratch folder (under --work), is its HOME, and goes with it.
  const std::string pwd = slurp(open + "/pwd.txt");
  CHECK(pwd.rfind(s / "pipetrace-grade-", 0) == 0);
  CHECK(slurp(open + "/home.txt") == pwd);
  for (const auto& e : fs::recursive_directory_iterator(s.dir))
    CHECK(e.path().filename() != "left-by-the-submission.txt");
}

TEST_CASE(
    "grade: every process the submitted build starts is ended with it, even one in a session of its own") {
  Scratch s("grade-sandbox-reap");
  const std::string open = open_folder(s);
  const std::string after_exit = open + "/touched-after-exit",
                    after_timeout = open + "/touched-after-timeout";
  // It starts a process that leaves its group and session, and exits (with a good trace).
  auto r = grade_body(s, "setsid sh -c 'sleep 3; touch " + after_exit + "' &");
  REQUIRE(r.size() == 1);
  CHECK(r[0].first == "");
  CHECK_FALSE(running(after_exit));
  // The same, then hangs past its timeout.
  r = grade_body(s, "setsid sh -c 'sleep 3; touch " + after_timeout + "' &\nsleep 30", 0.5);
  REQUIRE(r.size() == 1);
  CHECK(r[0].error == "the submission did not finish within 0.5 s and was stopped");
  CHECK_FALSE(running(after_timeout));
  // Had either survived, it would have touched its file by now (3 s after it started).
  std::this_thread::sleep_for(std::chrono::seconds(4));
  CHECK_FALSE(fs::exists(after_exit));
  CHECK_FALSE(fs::exists(after_timeout));
}

TEST_CASE(
    "grade: a grader running as root runs the submitted build as nobody, who cannot read the hidden scenes or the grader's files") {
  if (::geteuid() != 0) {
    MESSAGE("skipped: the test runs as uid "
            << ::geteuid() << ", not root, so the grader has no privilege to drop");
    return;
  }
  const passwd* nobody = ::getpwnam("nobody");
  REQUIRE(nobody != nullptr);
  Scratch s("grade-sandbox-user");
  const std::string open = open_folder(s);
  const std::string secret = s / "root-only.txt";
  put(secret, "top secret", 0600);
  fs::create_directories(s / "hidden");
  ::chmod((s / "hidden").c_str(), 0700);
  put(s / "hidden/hard-7.json", kTriangle);
  // It reports who it is and what it could read; reading its own scene and listing its own
  // folder are the controls (the same commands do work where they may).
  const std::string seen = quote(open + "/seen.txt");
  const std::string body =
      "id -u >> " + seen + "\nid -G >> " + seen +
      "\ntry() { if \"$@\" >/dev/null 2>&1; then echo \"could $*\" >> " + seen +
      "; fi; }\ntry cat \"$2\"\ntry ls .\ntry cat " + quote(s / "hidden/hard-7.json") +
      "\ntry cat " + quote(secret) +
      "\ntry ls ..\ntry ls ../grader\ntry cat ../grader/output-0-one.txt\n"
      // The hidden scene's folder, by its name, while the visible scene runs: not made yet.
      "case \"$2\" in */one.json) try cat ../box-1-hidden-1/hidden-1.json ;; esac\n"
      "echo written > sub-wrote.txt || exit 9";
  const auto r = grade_body(s, body, 60, s / "hidden");
  REQUIRE(r.size() == 2);
  CHECK(r[0].first == "");
  CHECK(r[1].first == "");
  std::istringstream lines(slurp(open + "/seen.txt"));
  std::vector<std::string> got;
  for (std::string line; std::getline(lines, line);) got.push_back(line);
  // Twice (the visible scene, then the hidden one): nobody's user and group, no other groups,
  // its own scene and folder readable, nothing else.
  const std::string uid = std::to_string(nobody->pw_uid), gid = std::to_string(nobody->pw_gid);
  const std::vector<std::string> once = {uid, gid, "could cat " + s.str() + "/pipetrace-grade-",
                                         "could ls ."};
  REQUIRE(got.size() == 8);
  for (int run = 0; run < 2; ++run) {
    CHECK(got[4 * run + 0] == uid);
    CHECK(got[4 * run + 1] == gid);
    CHECK(got[4 * run + 2].rfind(once[2], 0) == 0);
    CHECK(got[4 * run + 3] == once[3]);
  }
  CHECK(uid != "0");
  // An unknown --run-as is refused, naming the option; a hidden folder nobody can read, too.
  BinaryOptions o;
  o.scenes = s / "scenes", o.binary = s / "submission.sh", o.work = s.str(),
  o.run_as = "no-such-user-pt16";
  CHECK(refusal(o).rfind("--run-as no-such-user-pt16: no such user", 0) == 0);
  o.run_as = "root";
  CHECK(refusal(o) ==
        "--run-as root: that is root; the submission must run as an unprivileged user");
  o.run_as = "", o.hidden = s / "hidden";
  ::chmod((s / "hidden").c_str(), 0755);
  CHECK(refusal(o).find("who can read " + s.str() + "/hidden/hard-7.json;") != std::string::npos);
  // A --work folder nobody cannot pass through, and a binary in a folder nobody cannot enter.
  o.hidden = "";
  fs::create_directories(s / "closed");
  ::chmod((s / "closed").c_str(), 0700);
  o.work = s / "closed";
  CHECK(refusal(o).find(
            "who cannot reach its folder there: the user nobody cannot pass through the folder " +
            s.str() + "/closed (mode 0700)") != std::string::npos);
  o.work = s.str();
  fs::copy_file(s / "submission.sh", s / "closed/submission.sh");
  o.binary = s / "closed/submission.sh";
  CHECK(refusal(o).find("who cannot run it: the user nobody cannot pass through the folder " +
                        s.str() + "/closed (mode 0700)") != std::string::npos);
}

TEST_CASE(
    "grade: a submitted build that points its trace folder at the reference's trace fails the scene") {
  // Its folder's parent is the grader's scratch, where the reference's traces are, by a name it
  // can work out: a symlink there would have the grader compare the reference with itself.
  Scratch s("grade-sandbox-link");
  const std::string body =
      "out=; prev=; for a in \"$@\"; do [ \"$prev\" = -o ] && out=$a; prev=$a; done\n"
      "box=$(basename \"$(dirname \"$out\")\")\n"
      "ln -s \"../grader/reference-${box#box-}\" \"$out\" && exit 0\nexit 9";
  const auto r = grade_body(s, body);
  REQUIRE(r.size() == 1);
  CHECK(r[0].error.find("is a symlink") != std::string::npos);
  for (const CheckResult& c : r[0].checks) CHECK(c.status != Status::Pass);
}

TEST_CASE("grade: the submitted build inherits no open file of the grader's but its output") {
  Scratch s("grade-sandbox-fds");
  const std::string open = open_folder(s);
  // A file the grader holds open without close-on-exec, as a library might.
  const int leaked = ::open((s / "leaked.txt").c_str(), O_WRONLY | O_CREAT, 0600);
  REQUIRE(leaked > 2);
  // ls lists its own descriptors: 0, 1 and 2, and 3, the folder it reads.
  const auto r = grade_body(s, "ls /proc/self/fd > " + quote(open + "/fds.txt"));
  ::close(leaked);
  REQUIRE(r.size() == 1);
  CHECK(slurp(open + "/fds.txt") == "0\n1\n2\n3\n");
}
