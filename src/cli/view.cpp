// `pipetrace view TRACE_DIR`: serves the web viewer and one trace on 127.0.0.1 only.
// Exactly these folders are served: the viewer's own files (web/app, and KaTeX from web's npm
// packages) under /, the trace folder under /trace/, and with `view A B` B under /compare/. A
// request is answered only when its path, resolved, is a regular file inside one of them with an
// extension on the list below.
#include "cli/view.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

#include <httplib.h>

#include "cli/explain.h"
#include "scene/scene.h"

namespace pt {
namespace {

namespace fs = std::filesystem;

const std::map<std::string, std::string> kTypes = {{".html", "text/html; charset=utf-8"},
                                                   {".js", "text/javascript; charset=utf-8"},
                                                   {".mjs", "text/javascript; charset=utf-8"},
                                                   {".css", "text/css; charset=utf-8"},
                                                   {".json", "application/json"},
                                                   {".png", "image/png"},
                                                   {".exr", "image/x-exr"},
                                                   {".woff2", "font/woff2"},
                                                   {".woff", "font/woff"},
                                                   {".ttf", "font/ttf"},
                                                   {".svg", "image/svg+xml"}};

// The file `rel` inside `root`, or "" if it is not one we serve (outside root, a folder, a
// link out of it, an extension not on the list).
std::string inside(const fs::path& root, const std::string& rel) {
  if (rel.find('\0') != std::string::npos) return "";
  for (const auto& part : fs::path(rel))
    if (part == "..") return "";
  std::error_code ec;
  const fs::path file = fs::weakly_canonical(root / fs::path(rel).relative_path(), ec);
  if (ec) return "";
  const std::string r = root.string(), f = file.string();
  if (f.size() <= r.size() || f.compare(0, r.size(), r) != 0 || f[r.size()] != '/') return "";
  if (!fs::is_regular_file(file, ec) || !kTypes.count(file.extension().string())) return "";
  return f;
}

bool send_file(const std::string& path, httplib::Response& res) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  res.set_content(ss.str(), kTypes.at(fs::path(path).extension().string()).c_str());
  return true;
}

// A browser keeps a few connections open between requests, and each open connection holds one
// of the server's threads (cpp-httplib serves a connection on one thread until it closes). So
// that idle or slow clients cannot hold them all: many threads, and a connection that sends
// nothing for a second is closed (a browser simply opens another). One that trickles a byte a
// second still holds its thread; there are 64 of them.
void configure_connections(httplib::Server& server) {
  server.new_task_queue = [] { return new httplib::ThreadPool(64); };
  server.set_read_timeout(1, 0);
  server.set_write_timeout(5, 0);
  server.set_keep_alive_timeout(1);
}

// The Host header a browser sends for this server: 127.0.0.1, localhost or [::1], with its
// port. Anything else is a page elsewhere that a DNS name now points here (DNS rebinding).
bool local_host(std::string_view host, int port) {
  const std::string p = std::to_string(port);
  for (std::string_view name : {"127.0.0.1:", "localhost:", "[::1]:"})
    if (host.starts_with(name) && host.substr(name.size()) == p) return true;
  return false;
}

fs::path canonical_dir(const std::string& dir, const std::string& what) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": " + what);
  return fs::canonical(dir);
}

}  // namespace

// PIPETRACE_WEB if set; else a web/ folder beside the folder this executable is in, as in a
// student kit (kit/build/pipetrace finds kit/web: the kit's library was compiled in another
// tree); else the source tree pipetrace was built from.
std::string web_dir() {
  if (const char* env = std::getenv("PIPETRACE_WEB")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && fs::is_directory(exe.parent_path().parent_path() / "web" / "app", ec))
    return (exe.parent_path().parent_path() / "web").string();
  return PIPETRACE_WEB_DIR;
}

int serve_viewer(const std::string& trace_dir, const std::string& compare_dir, int port,
                 const std::function<void(const std::string&)>& ready) {
  const fs::path trace = canonical_dir(
      trace_dir, "no such trace folder; give the folder written by pipetrace trace -o");
  std::error_code ec;
  // A trace folder (trace.json), an animation's (animation.json, one trace per frame-NNNN/) or
  // an accuracy study's (accuracy.json, written by pipetrace bench --accuracy).
  if (!fs::is_regular_file(trace / "trace.json", ec) &&
      !fs::is_regular_file(trace / "animation.json", ec) &&
      !fs::is_regular_file(trace / "accuracy.json", ec))
    throw InputError(
        trace_dir +
        ": has neither trace.json nor animation.json nor accuracy.json, so it is not a finished trace; " +
        "run pipetrace trace SCENE -o " + trace_dir +
        " (add --frames all for an animated scene), or pipetrace bench --accuracy SCENE -o " +
        trace_dir);
  // The trace to compare with: one trace folder, served under /compare/.
  fs::path compare;
  if (!compare_dir.empty()) {
    compare = canonical_dir(compare_dir,
                            "no such trace folder to compare with; give a folder written by "
                            "pipetrace trace -o");
    if (!fs::is_regular_file(trace / "trace.json", ec))
      throw InputError(trace_dir +
                       ": not a single trace (an animation's or an accuracy study's "
                       "folder); the viewer compares two traces, each written by "
                       "pipetrace trace SCENE -o DIR");
    if (!fs::is_regular_file(compare / "trace.json", ec))
      throw InputError(compare_dir +
                       ": has no trace.json; the viewer compares two single traces, each written "
                       "by pipetrace trace SCENE -o DIR");
  }
  const fs::path app = canonical_dir(
      web_dir() + "/app",
      "the viewer's files are missing (web/app); set PIPETRACE_WEB to pipetrace's web folder");
  const fs::path katex_dir = web_dir() + "/node_modules/katex/dist";
  if (!fs::is_directory(katex_dir, ec))
    throw InputError(katex_dir.string() +
                     ": KaTeX is not installed; run tools/setup (it runs npm ci in web/)");
  const fs::path katex = fs::canonical(katex_dir);

  httplib::Server server;
  configure_connections(server);
  server.set_default_headers(
      {{"X-Content-Type-Options", "nosniff"},
       {"Cache-Control", "no-store"},
       // No inline or foreign scripts: a trace string can never run.
       {"Content-Security-Policy",
        "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' blob: data:; "
        "font-src 'self'; connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'"}});
  // Debian's cpp-httplib is built with Brotli and compresses every text response at its
  // highest level, which takes a second per file here. On 127.0.0.1 compression buys nothing:
  // drop the request's Accept-Encoding before routing. (The Request is the server's own,
  // non-const object, handed to handlers as const.)
  int bound = 0;  // the port, once bound (below)
  server.set_pre_routing_handler([&](const httplib::Request& req, httplib::Response& res) {
    if (!local_host(req.get_header_value("Host"), bound)) {
      res.status = 403;
      res.set_content(
          "refused: pipetrace view answers only requests addressed to 127.0.0.1, localhost or "
          "[::1] with its port (this one named another host: a page elsewhere, through DNS "
          "rebinding?)\n",
          "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    }
    const_cast<httplib::Request&>(req).headers.erase("Accept-Encoding");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // explain's answers for the inspector: /explain/polygon/N and /explain/pixel/I,J, as JSON;
  // a question explain refuses gets its message (422), which the page shows.
  auto answer = [](httplib::Response& res, const std::function<ojson()>& ask) {
    const auto dump = [](const ojson& j) {
      return j.dump(-1, ' ', false, ojson::error_handler_t::replace);
    };
    try {
      res.set_content(dump(ask()), "application/json");
    } catch (const InputError& e) {
      res.status = 422;
      res.set_content(dump({{"error", e.what()}}), "application/json");
    } catch (const std::exception& e) {
      res.status = 500;
      res.set_content(dump({{"error", std::string("explain failed: ") + e.what()}}),
                      "application/json");
    }
  };
  server.Get(R"(/explain/polygon/([0-9]{1,9}))", [&](const httplib::Request& req,
                                                     httplib::Response& res) {
    answer(res, [&] { return explain_polygon_json(trace.string(), std::stoll(req.matches[1])); });
  });
  server.Get(R"(/explain/pixel/([0-9]{1,5}),([0-9]{1,5}))",
             [&](const httplib::Request& req, httplib::Response& res) {
               answer(res, [&] {
                 return explain_pixel_json(trace.string(), std::stoi(req.matches[1]),
                                           std::stoi(req.matches[2]));
               });
             });
  server.Get(R"(/(.*))", [&](const httplib::Request& req, httplib::Response& res) {
    const std::string path = req.matches[1];
    std::string file;
    if (path.empty())
      file = inside(app, "index.html");
    else if (path.rfind("trace/", 0) == 0)
      file = inside(trace, path.substr(6));
    else if (path.rfind("compare/", 0) == 0 && !compare.empty())
      file = inside(compare, path.substr(8));
    else if (path.rfind("vendor/katex/", 0) == 0)
      file = inside(katex, path.substr(13));
    else
      file = inside(app, path);
    if (file.empty() || !send_file(file, res)) {
      res.status = 404;
      res.set_content("not found: pipetrace view serves the viewer and the trace folder only\n",
                      "text/plain");
    }
  });
  bound = port ? (server.bind_to_port("127.0.0.1", port) ? port : -1)
               : server.bind_to_any_port("127.0.0.1");
  if (bound <= 0)
    throw InputError(
        "--port " + std::to_string(port) +
        ": cannot listen on 127.0.0.1 there (in use?); leave --port out (or give 0) to pick a free one");
  ready("http://127.0.0.1:" + std::to_string(bound) + "/" +
        (compare.empty() ? "" : "#compare=compare/"));
  return server.listen_after_bind() ? 0 : 3;
}

}  // namespace pt
