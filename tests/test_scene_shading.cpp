// The scene format's shading features: "shading" and "interpolation" (scene-wide, per object,
// inherited by children), per-vertex "normals" and "uv", material textures (image files and
// checkers), OBJ "vn" / "vt" lines, and the command line's --shading / --interpolation.
//
// Every expected value is worked out from the input each test writes (or from the fixture files
// in tests/scenes/shading-input, whose comments say what they hold), never copied from output.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "images.h"
#include "pipeline/reflection.h"
#include "scene/load.h"
#include "scene/scene.h"
#include "scratch.h"

namespace doctest {
template <>
struct StringMaker<glm::dvec2> {
  static String convert(const glm::dvec2& v) {
    std::ostringstream os;
    os.precision(17);
    os << "(" << v.x << ", " << v.y << ")";
    return os.str().c_str();
  }
};
template <>
struct StringMaker<glm::dvec3> {
  static String convert(const glm::dvec3& v) {
    std::ostringstream os;
    os.precision(17);
    os << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return os.str().c_str();
  }
};
}  // namespace doctest

namespace fs = std::filesystem;
using pt::dvec2;
using pt::dvec3;
using pt::ojson;

namespace {

const std::string kSource = PIPETRACE_SOURCE_DIR;
const std::string kInput = kSource + "/tests/scenes/shading-input";
const std::string kBinary = PIPETRACE_BINARY;

// A small valid scene: one front-facing quad in front of a camera at the origin.
ojson base_scene() {
  return ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 32, "height": 24 },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1 },
    "objects": [
      { "name": "quad",
        "vertices": [[-1, -1, 5], [-1, 1, 5], [1, 1, 5], [1, -1, 5]],
        "faces": [[0, 1, 2, 3]] }
    ]
  })");
}

std::string with(const std::function<void(ojson&)>& edit) {
  ojson j = base_scene();
  edit(j);
  return j.dump();
}

// The base scene's object made to use an OBJ file instead of its inline mesh.
std::string with_mesh(
    const std::string& mesh, const std::function<void(ojson&)>& edit = [](ojson&) {}) {
  return with([&](ojson& j) {
    j["objects"][0].erase("vertices");
    j["objects"][0].erase("faces");
    j["objects"][0]["mesh"] = mesh;
    j["objects"][0]["transform"] = ojson::parse(R"([{"translate": [0, 0, 5]}])");
    edit(j);
  });
}

pt::Scene parse(const std::string& text, const std::string& dir = kInput) {
  return pt::parse_scene(text, "shading.json", dir);
}

// The message of the InputError the text raises, or a marker that makes every check fail.
std::string error_of(const std::string& text, const std::string& dir = kInput) {
  try {
    pt::parse_scene(text, "bad.json", dir);
  } catch (const pt::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not an InputError: ") + e.what() + ">";
  }
  return "<no error>";
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// The text must be refused, and the message must contain every part.
void expect_error(const std::string& text, const std::vector<std::string>& parts,
                  const std::string& dir = kInput) {
  const std::string msg = error_of(text, dir);
  INFO("message: " << msg);
  CHECK_FALSE(has(msg, "<no error>"));
  CHECK_FALSE(has(msg, "<not an InputError"));
  for (const std::string& p : parts)
    CHECK_MESSAGE(has(msg, p), "the message lacks \"" << p << "\"");
}

// Writes an 8-bit (or 16-bit) image with OpenImageIO; row 0 of `px` is the top row.
template <class T>
void write_image(const std::string& path, int w, int h, int nch, const std::vector<T>& px) {
  REQUIRE(px.size() == size_t(w) * h * nch);
  if (nch == 2) return pt::test::write_image(path, w, h, nch, px.data(), {"Y", "A"}, 1);
  pt::test::write_image(path, w, h, nch, px.data(), {}, nch == 4 ? 3 : -1);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// A scene whose one object is textured with the file at `path`.
std::string textured_by(const std::string& path, const std::string& sampling = "") {
  return with([&](ojson& j) {
    ojson tex = {{"file", path}};
    if (!sampling.empty()) tex["sampling"] = sampling;
    j["objects"][0]["material"] = {{"texture", tex}};
    j["objects"][0]["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");
  });
}

const pt::Texture& texture_of(pt::Scene&&, size_t = 0) = delete;  // it would dangle
const pt::Texture& texture_of(const pt::Scene& s, size_t object = 0) {
  REQUIRE(s.objects.size() > object);
  REQUIRE(s.objects[object].material.texture);
  return *s.objects[object].material.texture;
}

// Texel (col, row) channel c, row 0 at the top.
float texel(const pt::Texture& t, int col, int row, int c) {
  return t.rgb[(size_t(row) * t.width + col) * 3 + c];
}

void check_texel(const pt::Texture& t, int col, int row, std::array<double, 3> want) {
  for (int c = 0; c < 3; ++c) {
    INFO("texel column " << col << ", row " << row << ", channel " << c);
    CHECK(texel(t, col, row, c) == doctest::Approx(want[c]).epsilon(1e-6));
  }
}

// The standard PNG / zlib CRC-32 (polynomial 0xEDB88320), for re-signing a patched chunk.
uint32_t crc32(const unsigned char* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

void put_be32(std::string& s, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) s[at + k] = char((v >> (24 - 8 * k)) & 0xFF);
}

void put_chunk(std::string& png, const char* type, const std::string& data) {
  std::string chunk = std::string(type, 4) + data;
  std::string len(4, '\0');
  put_be32(len, 0, uint32_t(data.size()));
  std::string crc(4, '\0');
  put_be32(crc, 0, crc32(reinterpret_cast<const unsigned char*>(chunk.data()), chunk.size()));
  png += len + chunk + crc;
}

// A PNG written byte by byte, so the stored samples are exactly `bytes` (no library in between
// to premultiply or un-premultiply alpha): 8 bits per sample, colour type 0 grey, 2 RGB,
// 4 grey + alpha, 6 RGBA; each row is filter byte 0 and its samples; the zlib stream is one
// "stored" (uncompressed) deflate block, then the Adler-32 of the raw data.
void write_png_by_hand(const std::string& path, int w, int h, int colour_type,
                       const std::vector<unsigned char>& bytes) {
  const int nch = colour_type == 0 ? 1 : colour_type == 2 ? 3 : colour_type == 4 ? 2 : 4;
  REQUIRE(bytes.size() == size_t(w) * h * nch);
  std::string raw;
  for (int j = 0; j < h; ++j) {
    raw += '\0';
    raw.append(reinterpret_cast<const char*>(bytes.data()) + size_t(j) * w * nch, size_t(w) * nch);
  }
  REQUIRE(raw.size() < 65536);
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  std::string z = "\x78\x01";
  z += '\x01';  // final block, stored
  z += char(raw.size() & 0xFF), z += char(raw.size() >> 8);
  z += char(~raw.size() & 0xFF), z += char((~raw.size() >> 8) & 0xFF);
  z += raw;
  std::string adler(4, '\0');
  put_be32(adler, 0, (b << 16) | a);
  z += adler;
  std::string ihdr(13, '\0');
  put_be32(ihdr, 0, uint32_t(w));
  put_be32(ihdr, 4, uint32_t(h));
  ihdr[8] = 8, ihdr[9] = char(colour_type);  // compression, filter, interlace: 0
  std::string png = "\x89PNG\r\n\x1a\n";
  put_chunk(png, "IHDR", ihdr);
  put_chunk(png, "IDAT", z);
  put_chunk(png, "IEND", "");
  spit(path, png);
}

// A real 1 x 1 PNG whose IHDR then claims w x h. A PNG starts with an 8-byte signature; the
// IHDR chunk follows: length (bytes 8-11), "IHDR" (12-15), width (16-19), height (20-23), five
// more bytes of data (24-28), and the CRC of type + data (29-32).
void write_lying_png(const std::string& path, uint32_t w, uint32_t h, bool fix_crc) {
  write_image<unsigned char>(path, 1, 1, 3, {10, 20, 30});
  std::string png = slurp(path);
  REQUIRE(png.size() > 33);
  REQUIRE(png.substr(12, 4) == "IHDR");
  put_be32(png, 16, w);
  put_be32(png, 20, h);
  if (fix_crc)
    put_be32(png, 29, crc32(reinterpret_cast<const unsigned char*>(png.data()) + 12, 17));
  spit(path, png);
}

// The OBJ fixtures: what a corner should carry, worked out from the file's lines.
struct Corner {
  dvec3 p;
  dvec2 uv;
  dvec3 n;
};

// Every corner of the loaded object must carry what the file's "f" lines name.
void check_corners(const pt::Object& o, const std::vector<Corner>& want, bool uv, bool normals) {
  REQUIRE(o.corners.size() == want.size());
  for (size_t k = 0; k < want.size(); ++k) {
    INFO("corner " << k);
    const uint32_t v = o.corners[k];
    REQUIRE(v < o.vertices.size());
    CHECK(o.vertices[v] == want[k].p);
    if (uv) {
      REQUIRE(v < o.uv.size());
      // tinyobjloader's own number parser is not always correctly rounded: allow an ulp or two.
      INFO("uv " << doctest::toString(o.uv[v]) << ", want " << doctest::toString(want[k].uv));
      CHECK(glm::length(o.uv[v] - want[k].uv) < 1e-12);
    }
    if (normals) {
      REQUIRE(v < o.normals.size());
      CHECK(glm::length(o.normals[v] - want[k].n) < 1e-12);
    }
  }
}

// Running the binary.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Run {
  int code = -1;
  std::string out, err;
};

Run pipetrace(const std::string& args, const Scratch& logs) {
  const std::string out = logs / "stdout.txt", err = logs / "stderr.txt";
  const std::string cmd = quote(kBinary) + " " + args + " > " + quote(out) + " 2> " + quote(err);
  const int status = std::system(cmd.c_str());
  Run r;
  r.code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

struct Picture {
  int w = 0, h = 0, nch = 0;
  std::vector<unsigned char> px;
  int at(int i, int j, int c) const { return px[(size_t(j) * w + i) * nch + c]; }
};

Picture read_png(const std::string& path) {
  Picture p;
  pt::ImageFormat f;
  p.px = pt::test::read_image<unsigned char>(path, f);
  p.w = f.width, p.h = f.height, p.nch = f.channels;
  return p;
}

ojson read_json(const std::string& path) {
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), path << " cannot be opened");
  return ojson::parse(in);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// "shading" and "interpolation"

TEST_CASE(
    "scene shading: without \"shading\" and \"interpolation\" the scene is flat and affine, and says so") {
  pt::Scene s = parse(base_scene().dump());
  CHECK(s.shading == pt::Shading::Flat);
  CHECK(s.interpolation == pt::Interpolation::Affine);
  REQUIRE(s.objects.size() == 1);
  CHECK(s.objects[0].shading == pt::Shading::Flat);
  CHECK(s.defaults_applied.value("shading", std::string()) == "flat");
  CHECK(s.defaults_applied.value("interpolation", std::string()) == "affine");
}

TEST_CASE(
    "scene shading: every shading and interpolation name is read, and a given value is no default") {
  const std::pair<const char*, pt::Shading> shadings[] = {{"none", pt::Shading::None},
                                                          {"flat", pt::Shading::Flat},
                                                          {"gouraud", pt::Shading::Gouraud},
                                                          {"phong", pt::Shading::Phong}};
  for (const auto& shading : shadings) {
    const char* name = shading.first;
    const pt::Shading want = shading.second;
    INFO("shading " << name);
    pt::Scene s = parse(with([&](ojson& j) {
      j["shading"] = name;
      j["interpolation"] = "perspective";
    }));
    CHECK(s.shading == want);
    CHECK(s.objects[0].shading == want);
    CHECK(s.interpolation == pt::Interpolation::Perspective);
    CHECK_FALSE(s.defaults_applied.contains("shading"));
    CHECK_FALSE(s.defaults_applied.contains("interpolation"));
  }
  pt::Scene a = parse(with([](ojson& j) { j["interpolation"] = "affine"; }));
  CHECK(a.interpolation == pt::Interpolation::Affine);
  CHECK_FALSE(a.defaults_applied.contains("interpolation"));
}

TEST_CASE(
    "scene shading: an object's \"shading\" overrides the scene's and is inherited by its children") {
  // objects[0] (phong) has children [0] (nothing: phong from its parent) and [1] (none), and [1]
  // has a child (nothing: none from its parent); objects[1] says nothing: the scene's gouraud.
  // Flattened, parents before children in file order: 0, 0.0, 0.1, 0.1.0, 1.
  const std::string text = with([](ojson& j) {
    j["shading"] = "gouraud";
    ojson quad = j["objects"][0];
    ojson root = quad;
    root["name"] = "root";
    root["shading"] = "phong";
    root["children"] = ojson::parse(R"([
      { "name": "inherits phong" },
      { "name": "none", "shading": "none", "children": [ { "name": "inherits none" } ] }
    ])");
    ojson other = quad;
    other["name"] = "scene default";
    j["objects"] = ojson::array({root, other});
  });
  pt::Scene s = parse(text);
  REQUIRE(s.objects.size() == 5);
  const std::array<std::pair<const char*, pt::Shading>, 5> want = {
      {{"objects[0]", pt::Shading::Phong},
       {"objects[0].children[0]", pt::Shading::Phong},
       {"objects[0].children[1]", pt::Shading::None},
       {"objects[0].children[1].children[0]", pt::Shading::None},
       {"objects[1]", pt::Shading::Gouraud}}};
  for (size_t k = 0; k < want.size(); ++k) {
    INFO("object " << k << " (" << s.objects[k].name << ")");
    CHECK(s.objects[k].path == want[k].first);
    CHECK(s.objects[k].shading == want[k].second);
  }
  CHECK(s.shading == pt::Shading::Gouraud);
}

// ---------------------------------------------------------------------------------------------
// Inline "normals" and "uv"

TEST_CASE(
    "scene shading: inline \"normals\" and \"uv\" are kept, one per vertex, in vertex order") {
  pt::Scene s = parse(with([](ojson& j) {
    j["objects"][0]["normals"] =
        ojson::parse("[[0, 0, -1], [0, 0.6, -0.8], [0.6, 0, -0.8], [-1, 0, 0]]");
    j["objects"][0]["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [0.25, -2.5]]");
  }));
  const pt::Object& o = s.objects[0];
  REQUIRE(o.normals.size() == 4);
  CHECK(o.normals[0] == dvec3(0, 0, -1));
  CHECK(o.normals[1] == dvec3(0, 0.6, -0.8));
  CHECK(o.normals[2] == dvec3(0.6, 0, -0.8));
  CHECK(o.normals[3] == dvec3(-1, 0, 0));
  REQUIRE(o.uv.size() == 4);
  CHECK(o.uv[0] == dvec2(0, 0));
  CHECK(o.uv[1] == dvec2(0, 1));
  CHECK(o.uv[2] == dvec2(1, 1));
  CHECK(o.uv[3] == dvec2(0.25, -2.5));  // outside [0, 1] is allowed: the texture repeats
  // Without them, neither is invented at load time.
  pt::Scene bare = parse(base_scene().dump());
  CHECK(bare.objects[0].normals.empty());
  CHECK(bare.objects[0].uv.empty());
}

TEST_CASE("scene shading: bad \"normals\" and \"uv\" are refused, naming the path") {
  auto obj = [](const char* key, const char* json) {
    return with([&](ojson& j) { j["objects"][0][key] = ojson::parse(json); });
  };
  SUBCASE("three normals for four vertices") {
    expect_error(obj("normals", "[[0, 0, -1], [0, 0, -1], [0, 0, -1]]"),
                 {"bad.json", "objects[0].normals", "4", "3"});
  }
  SUBCASE("five uv for four vertices") {
    expect_error(obj("uv", "[[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]]"),
                 {"bad.json", "objects[0].uv", "4", "5"});
  }
  SUBCASE("a zero normal (the third)") {
    expect_error(obj("normals", "[[0, 0, -1], [0, 0, -1], [0, 0, 0], [0, 0, -1]]"),
                 {"bad.json", "objects[0].normals[2]", "zero"});
  }
  SUBCASE("a normal of two numbers") {
    expect_error(obj("normals", "[[0, 0, -1], [0, -1], [0, 0, -1], [0, 0, -1]]"),
                 {"bad.json", "objects[0].normals[1]", "3 numbers"});
  }
  SUBCASE("a normal with a string in it") {
    expect_error(obj("normals", R"([[0, 0, -1], [0, 0, -1], [0, 0, -1], [0, "up", -1]])"),
                 {"bad.json", "objects[0].normals[3][1]", "number"});
  }
  SUBCASE("a uv of three numbers") {
    expect_error(obj("uv", "[[0, 0], [0, 1, 0], [1, 1], [1, 0]]"),
                 {"bad.json", "objects[0].uv[1]", "[u, v]"});
  }
  SUBCASE("normals as an object") {
    expect_error(obj("normals", R"({"x": 1})"), {"bad.json", "objects[0].normals", "array"});
  }
  SUBCASE("\"normals\" beside a mesh file") {
    expect_error(
        with_mesh("quad_vt_vn.obj",
                  [](ojson& j) { j["objects"][0]["normals"] = ojson::parse("[[0, 0, -1]]"); }),
        {"bad.json", "objects[0].normals", "vn"});
  }
  SUBCASE("\"uv\" beside a mesh file") {
    expect_error(with_mesh("quad_vt_vn.obj",
                           [](ojson& j) { j["objects"][0]["uv"] = ojson::parse("[[0, 0]]"); }),
                 {"bad.json", "objects[0].uv", "vt"});
  }
}

// ---------------------------------------------------------------------------------------------
// Checker textures

TEST_CASE(
    "scene shading: a checker's square at u = v = 0 (the image's last row, first column) has the first colour") {
  // 4 squares of 2 texels on a side: 8 x 8 texels. Square (i, j) counts i from the left and j
  // from the bottom; (0, 0) has colour A and neighbours alternate, so A where i + j is even.
  // Row 0 is the top (j = 3): squares i = 0..3 give B A B A.
  const char* picture[8] = {"BBAABBAA", "BBAABBAA", "AABBAABB", "AABBAABB",
                            "BBAABBAA", "BBAABBAA", "AABBAABB", "AABBAABB"};
  const std::array<double, 3> A = {1, 0.5, 0}, B = {0, 0.25, 1};
  for (const char* key : {"colours", "colors"}) {
    INFO("spelt \"" << key << "\"");
    pt::Scene s = parse(with([&](ojson& j) {
      j["objects"][0]["material"]["texture"] = {
          {"checker", {{"squares", 4}, {"size", 8}, {key, {{1, 0.5, 0}, {0, 0.25, 1}}}}}};
      j["objects"][0]["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");
    }));
    const pt::Texture& t = texture_of(s);
    CHECK(t.source == "checker");
    REQUIRE(t.width == 8);
    REQUIRE(t.height == 8);
    REQUIRE(t.rgb.size() == 8 * 8 * 3);
    for (int row = 0; row < 8; ++row)
      for (int col = 0; col < 8; ++col) check_texel(t, col, row, picture[row][col] == 'A' ? A : B);
  }
}

TEST_CASE(
    "scene shading: a checker of 3 squares of 2 texels, and the default sampling is bilinear") {
  // 6 x 6 texels; the bottom row of squares (rows 4-5) reads A B A, the middle B A B, the top A B
  // A.
  const char* picture[6] = {"AABBAA", "AABBAA", "BBAABB", "BBAABB", "AABBAA", "AABBAA"};
  pt::Scene s = parse(with([](ojson& j) {
    j["objects"][0]["material"]["texture"] = ojson::parse(
        R"({"checker": {"squares": 3, "size": 6, "colours": [[0, 0, 0], [2, 3, 4]]}})");
    j["objects"][0]["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");
  }));
  const pt::Texture& t = texture_of(s);
  REQUIRE(t.width == 6);
  REQUIRE(t.height == 6);
  for (int row = 0; row < 6; ++row)
    for (int col = 0; col < 6; ++col)
      check_texel(t, col, row,
                  picture[row][col] == 'A' ? std::array<double, 3>{0, 0, 0}
                                           : std::array<double, 3>{2, 3, 4});
  CHECK(t.sampling == pt::Sampling::Bilinear);
  CHECK(s.defaults_applied.value("objects[0].material.texture.sampling", std::string()) ==
        "bilinear");
  // Given, "nearest" is used and is no default.
  pt::Scene n = parse(with([](ojson& j) {
    j["objects"][0]["material"]["texture"] =
        ojson::parse(R"({"checker": {"squares": 1, "size": 1}, "sampling": "nearest"})");
    j["objects"][0]["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");
  }));
  CHECK(texture_of(n).sampling == pt::Sampling::Nearest);
  CHECK_FALSE(n.defaults_applied.contains("objects[0].material.texture.sampling"));
}

TEST_CASE("scene shading: bad checkers and texture objects are refused, naming the path") {
  auto tex = [](const char* json) {
    return with([&](ojson& j) {
      j["objects"][0]["material"]["texture"] = ojson::parse(json);
      j["objects"][0]["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");
    });
  };
  SUBCASE("size 10 is not a multiple of 4 squares") {
    expect_error(tex(R"({"checker": {"squares": 4, "size": 10}})"),
                 {"bad.json", "objects[0].material.texture.checker", "10", "multiple", "4"});
  }
  SUBCASE("more squares than texels") {
    expect_error(tex(R"({"checker": {"squares": 8, "size": 4}})"),
                 {"bad.json", "objects[0].material.texture.checker", "multiple"});
  }
  SUBCASE("0 squares") {
    expect_error(tex(R"({"checker": {"squares": 0, "size": 4}})"),
                 {"bad.json", "objects[0].material.texture.checker.squares", "out of range"});
  }
  SUBCASE("a fractional size") {
    expect_error(tex(R"({"checker": {"squares": 2, "size": 4.5}})"),
                 {"bad.json", "objects[0].material.texture.checker.size", "whole number"});
  }
  SUBCASE("three colours") {
    expect_error(
        tex(R"({"checker": {"squares": 2, "size": 4, "colours": [[1, 1, 1], [0, 0, 0], [1, 0, 0]]}})"),
        {"bad.json", "objects[0].material.texture.checker.colours", "two colours"});
  }
  SUBCASE("a negative colour") {
    expect_error(
        tex(R"({"checker": {"squares": 2, "size": 4, "colors": [[1, 1, 1], [0, -0.5, 0]]}})"),
        {"bad.json", "objects[0].material.texture.checker.colors[1]", ">= 0"});
  }
  SUBCASE("a typo in the checker") {
    expect_error(tex(R"({"checker": {"sqares": 2, "size": 4}})"),
                 {"bad.json", "objects[0].material.texture.checker", "\"sqares\"",
                  "did you mean \"squares\"?"});
  }
  SUBCASE("both a file and a checker") {
    expect_error(tex(R"({"file": "a.png", "checker": {"squares": 2, "size": 4}})"),
                 {"bad.json", "objects[0].material.texture", "either"});
  }
  SUBCASE("neither a file nor a checker") {
    expect_error(tex(R"({"sampling": "nearest"})"),
                 {"bad.json", "objects[0].material.texture", "either"});
  }
  SUBCASE("an unknown sampling names the accepted ones") {
    expect_error(tex(R"({"checker": {"squares": 2, "size": 4}, "sampling": "trilinear"})"),
                 {"bad.json", "objects[0].material.texture.sampling", "\"trilinear\"", "nearest",
                  "bilinear"});
  }
}

TEST_CASE(
    "scene shading: a checker given both \"colours\" and \"colors\" is refused, as a material's colour is") {
  // A material with both "color" and "colour" is refused ("give one, not both"); a checker with
  // both spellings silently uses "colours" and ignores "colors": the user's value is dropped.
  expect_error(
      with([](ojson& j) {
        j["objects"][0]["material"]["texture"] = ojson::parse(
            R"({"checker": {"squares": 2, "size": 4, "colours": [[1, 1, 1], [0, 0, 0]], "colors": [[1, 0, 0], [0, 0, 1]]}})");
        j["objects"][0]["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");
      }),
      {"bad.json", "objects[0].material.texture.checker", "not both"});
}

TEST_CASE(
    "scene shading: a textured object without \"uv\" is refused, and a child inherits the texture and needs uv too") {
  SUBCASE("the object itself") {
    expect_error(with([](ojson& j) {
                   j["objects"][0]["material"]["texture"] =
                       ojson::parse(R"({"checker": {"squares": 2, "size": 4}})");
                 }),
                 {"bad.json", "objects[0]", "texture", "\"uv\""});
  }
  SUBCASE("a child with polygons but no uv, under a textured parent that has uv") {
    expect_error(with([](ojson& j) {
                   ojson& root = j["objects"][0];
                   root["material"]["texture"] =
                       ojson::parse(R"({"checker": {"squares": 2, "size": 4}})");
                   root["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");
                   ojson child = {{"vertices", root["vertices"]}, {"faces", root["faces"]}};
                   root["children"] = ojson::array({child});
                 }),
                 {"bad.json", "objects[0].children[0]", "\"uv\""});
  }
  SUBCASE("a group node without polygons needs no uv") {
    pt::Scene s = parse(with([](ojson& j) {
      ojson quad = j["objects"][0];
      quad["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");
      ojson group = ojson::parse(
          R"({"name": "group", "material": {"texture": {"checker": {"squares": 2, "size": 4}}}})");
      group["children"] = ojson::array({quad});
      j["objects"][0] = group;
    }));
    REQUIRE(s.objects.size() == 2);
    // inherited, the same texture
    CHECK(s.objects[1].material.texture == s.objects[0].material.texture);
  }
}

// ---------------------------------------------------------------------------------------------
// Image textures

TEST_CASE("scene shading: an RGB PNG texture is read as stored, row 0 at the top") {
  Scratch dir("rgb");
  // 3 x 2 texels, given top row first.
  const std::vector<unsigned char> px = {10,  20,  30,  40,  50,  60,  70,  80, 90,
                                         100, 110, 120, 130, 140, 150, 255, 0,  5};
  write_image(dir / "rgb.png", 3, 2, 3, px);
  pt::Scene s = parse(textured_by(dir / "rgb.png"), dir.str());
  const pt::Texture& t = texture_of(s);
  CHECK(t.source == dir / "rgb.png");
  REQUIRE(t.width == 3);
  REQUIRE(t.height == 2);
  REQUIRE(t.rgb.size() == 18);
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 3; ++col) {
      const unsigned char* p = &px[(row * 3 + col) * 3];
      check_texel(t, col, row, {p[0] / 255.0, p[1] / 255.0, p[2] / 255.0});
    }
  CHECK(t.sampling == pt::Sampling::Bilinear);
}

TEST_CASE("scene shading: texture coordinates (0, 0) are the image's bottom-left corner") {
  // The same 3 x 2 image. Nearest: (u, v) = (1/6, 3/4) is the middle of the top-left texel
  // (column 0, row 0); (5/6, 1/4) the middle of the bottom-right one (column 2, row 1).
  // Bilinear at u = 1/3, v = 3/4: halfway between the centres of texels (0, 0) and (1, 0).
  Scratch dir("uv");
  write_image<unsigned char>(
      dir / "rgb.png", 3, 2, 3,
      {10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120, 130, 140, 150, 255, 0, 5});
  pt::Scene near = parse(textured_by(dir / "rgb.png", "nearest"), dir.str());
  const pt::Texture& tn = texture_of(near);
  CHECK(tn.sampling == pt::Sampling::Nearest);
  auto close = [](dvec3 got, dvec3 want) {
    INFO("got " << got.x << ", " << got.y << ", " << got.z << "; want " << want.x << ", " << want.y
                << ", " << want.z);
    CHECK(glm::length(got - want) < 1e-6);
  };
  close(pt::sample(tn, {1.0 / 6, 0.75}), dvec3(10, 20, 30) / 255.0);
  close(pt::sample(tn, {5.0 / 6, 0.25}), dvec3(255, 0, 5) / 255.0);
  pt::Scene bi = parse(textured_by(dir / "rgb.png"), dir.str());
  close(pt::sample(texture_of(bi), {1.0 / 3, 0.75}), dvec3(25, 35, 45) / 255.0);
  close(pt::sample(texture_of(bi), {0.5, 0.75}), dvec3(40, 50, 60) / 255.0);
}

TEST_CASE("scene shading: a grey PNG gives three equal channels") {
  Scratch dir("grey");
  SUBCASE("grey") {
    write_image<unsigned char>(dir / "grey.png", 2, 2, 1, {0, 51, 102, 255});
    pt::Scene s = parse(textured_by(dir / "grey.png"), dir.str());
    const pt::Texture& t = texture_of(s);
    REQUIRE(t.width == 2);
    REQUIRE(t.height == 2);
    REQUIRE(t.rgb.size() == 12);
    check_texel(t, 0, 0, {0, 0, 0});
    check_texel(t, 1, 0, {0.2, 0.2, 0.2});
    check_texel(t, 0, 1, {0.4, 0.4, 0.4});
    check_texel(t, 1, 1, {1, 1, 1});
  }
  SUBCASE("grey with alpha: the alpha channel is not colour") {
    // Texels (grey, alpha): (200, 255), (200, 0); (100, 128), (0, 255).
    write_png_by_hand(dir / "ga.png", 2, 2, 4, {200, 255, 200, 0, 100, 128, 0, 255});
    pt::Scene s = parse(textured_by(dir / "ga.png"), dir.str());
    const pt::Texture& t = texture_of(s);
    REQUIRE(t.width == 2);
    REQUIRE(t.height == 2);
    REQUIRE(t.rgb.size() == 12);
    check_texel(t, 0, 0, {200 / 255.0, 200 / 255.0, 200 / 255.0});
    check_texel(t, 1, 0, {200 / 255.0, 200 / 255.0, 200 / 255.0});
    check_texel(t, 0, 1, {100 / 255.0, 100 / 255.0, 100 / 255.0});
    check_texel(t, 1, 1, {0, 0, 0});
  }
}

TEST_CASE(
    "scene shading: an RGBA PNG's alpha is ignored and its colours are as stored, not multiplied by alpha") {
  // Premultiplying would make (200, 100, 50) at alpha 128 about (100, 50, 25), and anything at
  // alpha 0 black.
  Scratch dir("rgba");
  write_png_by_hand(dir / "rgba.png", 2, 1, 6, {200, 100, 50, 128, 255, 255, 255, 0});
  pt::Scene s = parse(textured_by(dir / "rgba.png"), dir.str());
  const pt::Texture& t = texture_of(s);
  REQUIRE(t.width == 2);
  REQUIRE(t.height == 1);
  REQUIRE(t.rgb.size() == 6);
  check_texel(t, 0, 0, {200 / 255.0, 100 / 255.0, 50 / 255.0});
  check_texel(t, 1, 0, {1, 1, 1});
}

TEST_CASE(
    "scene shading: 16-bit and float textures keep their values, and a NaN texel is refused naming its row") {
  Scratch dir("deep");
  SUBCASE("16-bit PNG") {
    write_image<uint16_t>(dir / "deep.png", 1, 2, 3, {1000, 0, 65535, 32768, 1, 2});
    pt::Scene s = parse(textured_by(dir / "deep.png"), dir.str());
    const pt::Texture& t = texture_of(s);
    check_texel(t, 0, 0, {1000 / 65535.0, 0, 1});
    check_texel(t, 0, 1, {32768 / 65535.0, 1 / 65535.0, 2 / 65535.0});
  }
  SUBCASE("float EXR: values above 1 stay") {
    write_image<float>(dir / "hdr.exr", 2, 1, 3, {2.5f, 0.25f, 0.0f, 0.5f, 1.0f, 7.0f});
    pt::Scene s = parse(textured_by(dir / "hdr.exr"), dir.str());
    const pt::Texture& t = texture_of(s);
    check_texel(t, 0, 0, {2.5, 0.25, 0});
    check_texel(t, 1, 0, {0.5, 1, 7});
  }
  SUBCASE("float EXR with a NaN in row 2 (the third from the top)") {
    const float nan = std::nanf("");
    write_image<float>(dir / "nan.exr", 1, 3, 3, {0, 0, 0, 0, 0, 0, 0, nan, 0});
    expect_error(textured_by(dir / "nan.exr"),
                 {"bad.json", "objects[0].material.texture.file", "nan.exr", "finite", "row 2"},
                 dir.str());
  }
}

TEST_CASE("scene shading: a texture file is found relative to the scene file's folder") {
  Scratch dir("relative");
  fs::create_directories(dir.dir / "textures");
  write_image<unsigned char>(dir / "textures/one.png", 1, 1, 3, {0, 128, 255});
  spit(dir / "scene.json", textured_by("textures/one.png"));
  // load_scene takes the folder from the scene's path; the working directory is elsewhere.
  REQUIRE(fs::current_path() != dir.dir);
  pt::Scene s = pt::load_scene(dir / "scene.json");
  const pt::Texture& t = texture_of(s);
  CHECK(t.source == "textures/one.png");
  REQUIRE(t.width == 1);
  REQUIRE(t.height == 1);
  check_texel(t, 0, 0, {0, 128 / 255.0, 1});
  // parse_scene takes the folder as its third argument.
  pt::Scene again = parse(textured_by("textures/one.png"), dir.str());
  CHECK(texture_of(again).width == 1);
}

TEST_CASE(
    "scene shading: a missing, unreadable or non-image texture file is refused naming the scene, the path and the problem") {
  Scratch dir("badfile");
  SUBCASE("missing, from load_scene: the scene file and the resolved image path are named") {
    spit(dir / "scene.json", textured_by("textures/missing.png"));
    try {
      pt::load_scene(dir / "scene.json");
      FAIL("no error");
    } catch (const pt::InputError& e) {
      const std::string msg = e.what();
      INFO("message: " << msg);
      CHECK(has(msg, dir / "scene.json"));
      CHECK(has(msg, "objects[0].material.texture.file"));
      CHECK(has(msg, "missing.png"));
      CHECK(has(msg, "no such"));
    }
  }
  SUBCASE("a text file called .png") {
    spit(dir / "notes.png", "these are my notes, not a picture\n");
    expect_error(textured_by("notes.png"),
                 {"bad.json", "objects[0].material.texture.file", "notes.png", "not an image"},
                 dir.str());
  }
  SUBCASE("an empty file") {
    spit(dir / "empty.png", "");
    expect_error(textured_by("empty.png"),
                 {"bad.json", "objects[0].material.texture.file", "empty.png"}, dir.str());
  }
  SUBCASE("a folder") {
    fs::create_directories(dir.dir / "folder.png");
    expect_error(textured_by("folder.png"),
                 {"bad.json", "objects[0].material.texture.file", "folder.png"}, dir.str());
  }
  SUBCASE("a PNG cut short after its header") {
    std::vector<unsigned char> px(64 * 64 * 3);
    // not compressible to nothing
    for (size_t i = 0; i < px.size(); ++i) px[i] = (unsigned char)((i * 7919) % 251);
    write_image(dir / "cut.png", 64, 64, 3, px);
    const std::string whole = slurp(dir / "cut.png");
    REQUIRE(whole.size() > 200);
    spit(dir / "cut.png", whole.substr(0, whole.size() / 2));
    expect_error(textured_by("cut.png"),
                 {"bad.json", "objects[0].material.texture.file", "cut.png"}, dir.str());
  }
  SUBCASE("an invalid texture object names the texture, not the material") {
    expect_error(with([](ojson& j) {
                   j["objects"][0]["material"]["texture"] = "wood.png";
                   j["objects"][0]["uv"] = ojson::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");
                 }),
                 {"bad.json", "objects[0].material.texture", "expected an object"});
  }
}

TEST_CASE(
    "scene shading: a PNG whose header claims a huge size is refused, before its pixels are read") {
  Scratch dir("huge");
  SUBCASE("8192 x 4096 = 33554432 texels, with a valid CRC: over the 2^24 = 16777216 limit") {
    write_lying_png(dir / "huge.png", 8192, 4096, true);
    expect_error(
        textured_by("huge.png"),
        {"bad.json", "objects[0].material.texture.file", "huge.png", "8192 x 4096", "16777216"},
        dir.str());
  }
  SUBCASE("4097 x 4096, one column over the limit") {
    write_lying_png(dir / "over.png", 4097, 4096, true);
    expect_error(
        textured_by("over.png"),
        {"bad.json", "objects[0].material.texture.file", "over.png", "4097 x 4096", "16777216"},
        dir.str());
  }
  SUBCASE("100000 x 100000 with the CRC left wrong: some clear refusal naming the file, no crash") {
    write_lying_png(dir / "liar.png", 100000, 100000, false);
    expect_error(textured_by("liar.png"),
                 {"bad.json", "objects[0].material.texture.file", "liar.png"}, dir.str());
  }
  SUBCASE("the 1 x 1 PNG the lies are made from is fine") {
    write_lying_png(dir / "true.png", 1, 1, true);
    pt::Scene s = parse(textured_by("true.png"), dir.str());
    const pt::Texture& t = texture_of(s);
    CHECK(t.width == 1);
    check_texel(t, 0, 0, {10 / 255.0, 20 / 255.0, 30 / 255.0});
  }
}

// ---------------------------------------------------------------------------------------------
// OBJ "vn" and "vt"

TEST_CASE("scene shading: an OBJ square with vt and vn on every corner") {
  // f 1/1/1 4/4/1 3/3/1 2/2/1: four distinct (v, vt, vn), so four vertices.
  pt::Scene s = parse(with_mesh("quad_vt_vn.obj"));
  const pt::Object& o = s.objects[0];
  CHECK(o.vertices.size() == 4);
  CHECK(o.normals.size() == 4);
  CHECK(o.uv.size() == 4);
  REQUIRE(o.face_count() == 1);
  const dvec3 n(0, 0, -1);
  check_corners(o,
                {{{0, 0, 0}, {0, 0}, n},
                 {{0, 1, 0}, {0, 1}, n},
                 {{1, 1, 0}, {1, 1}, n},
                 {{1, 0, 0}, {1, 0}, n}},
                true, true);
  // A texture is then fine on it: the file gave the texture coordinates.
  CHECK_NOTHROW(parse(with_mesh("quad_vt_vn.obj", [](ojson& j) {
    j["objects"][0]["material"]["texture"] =
        ojson::parse(R"({"checker": {"squares": 2, "size": 4}})");
  })));
}

TEST_CASE(
    "scene shading: OBJ corners sharing v, vt and vn share a vertex, and a seam in vt splits it") {
  // strip_seam.obj: squares A, B, C. B reuses A's (2/2/1) and (3/3/1); C names positions 5 and 6
  // with new texture coordinates. Distinct (v, vt, vn): A 4 + B 2 + C 4 = 10, of 8 positions.
  pt::Scene s = parse(with_mesh("strip_seam.obj"));
  const pt::Object& o = s.objects[0];
  CHECK(o.vertices.size() == 10);
  CHECK(o.uv.size() == 10);
  CHECK(o.normals.size() == 10);
  REQUIRE(o.face_count() == 3);
  const dvec3 n(0, 0, -1);
  check_corners(o,
                {{{0, 0, 0}, {0, 0}, n},
                 {{0, 1, 0}, {0, 1}, n},
                 {{1, 1, 0}, {0.5, 1}, n},
                 {{1, 0, 0}, {0.5, 0}, n},
                 {{1, 0, 0}, {0.5, 0}, n},
                 {{1, 1, 0}, {0.5, 1}, n},
                 {{2, 1, 0}, {1, 1}, n},
                 {{2, 0, 0}, {1, 0}, n},
                 {{2, 0, 0}, {0, 0.25}, n},
                 {{2, 1, 0}, {0, 0.75}, n},
                 {{3, 1, 0}, {1, 0.75}, n},
                 {{3, 0, 0}, {1, 0.25}, n}},
                true, true);
  REQUIRE(o.corners.size() == 12);
  CHECK(o.corners[4] == o.corners[3]);  // B's 2/2/1 is A's
  CHECK(o.corners[5] == o.corners[2]);  // B's 3/3/1 is A's
  CHECK(o.corners[8] != o.corners[7]);  // C's 5/7/1 is not B's 5/5/1
  CHECK(o.corners[9] != o.corners[6]);  // C's 6/8/1 is not B's 6/6/1
}

TEST_CASE("scene shading: an OBJ cube with one normal per face has 24 vertices") {
  // 8 positions, 6 normals, each face naming its own normal: 6 x 4 distinct (v, vn).
  pt::Scene s = parse(with_mesh("cube_face_normals.obj"));
  const pt::Object& o = s.objects[0];
  CHECK(o.vertices.size() == 24);
  CHECK(o.normals.size() == 24);
  CHECK(o.uv.empty());  // no vt lines
  REQUIRE(o.face_count() == 6);
  const int face_v[6][4] = {{1, 4, 3, 2}, {5, 6, 7, 8}, {1, 5, 8, 4},
                            {2, 3, 7, 6}, {4, 8, 7, 3}, {1, 2, 6, 5}};
  const dvec3 pos[9] = {{},          {-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                        {-1, -1, 1}, {1, -1, 1},   {1, 1, 1},   {-1, 1, 1}};
  const dvec3 normal[6] = {{0, 0, -1}, {0, 0, 1}, {-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  std::vector<Corner> want;
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < 4; ++k) want.push_back({pos[face_v[f][k]], {}, normal[f]});
  check_corners(o, want, false, true);
  // Every corner is its own vertex, and lies on its face's plane: N . p = 1 for this cube.
  std::vector<uint32_t> sorted(o.corners.begin(), o.corners.end());
  std::sort(sorted.begin(), sorted.end());
  CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
  for (size_t f = 0; f < 6; ++f)
    for (uint32_t k = o.face_offsets[f]; k < o.face_offsets[f + 1]; ++k)
      CHECK(glm::dot(o.vertices[o.corners[k]], o.normals[o.corners[k]]) == 1.0);
}

TEST_CASE("scene shading: an OBJ giving normals for some faces only is read as if it gave none") {
  pt::Scene s = parse(with_mesh("partial_normals.obj"));
  const pt::Object& o = s.objects[0];
  CHECK(o.normals.empty());
  CHECK(o.uv.empty());
  // Then the positions are the vertices, in file order, and corners are "f" indices minus one.
  REQUIRE(o.vertices.size() == 6);
  CHECK(o.vertices[0] == dvec3(0, 0, 0));
  CHECK(o.vertices[4] == dvec3(2, 0, 0));
  CHECK(o.vertices[5] == dvec3(2, 1, 0));
  CHECK(o.corners == std::vector<uint32_t>{0, 3, 2, 1, 1, 2, 5, 4});
}

TEST_CASE(
    "scene shading: an OBJ with normals everywhere but vt on one face keeps the normals and drops the vt") {
  // Distinct (v, vn): face 1 with vn 1, four; face 2 with vn 2, four more (positions 2 and 3
  // again, but with the other normal): eight.
  pt::Scene s = parse(with_mesh("partial_uv.obj"));
  const pt::Object& o = s.objects[0];
  CHECK(o.uv.empty());
  CHECK(o.vertices.size() == 8);
  CHECK(o.normals.size() == 8);
  const dvec3 a(0, 0, -1), b(0, 0, 1);
  check_corners(o,
                {{{0, 0, 0}, {}, a},
                 {{0, 1, 0}, {}, a},
                 {{1, 1, 0}, {}, a},
                 {{1, 0, 0}, {}, a},
                 {{1, 0, 0}, {}, b},
                 {{1, 1, 0}, {}, b},
                 {{2, 1, 0}, {}, b},
                 {{2, 0, 0}, {}, b}},
                false, true);
}

TEST_CASE(
    "scene shading: OBJ normal and texture-coordinate indices past the end are refused naming the face") {
  SUBCASE("normal 2 of 1, in the second face (face 1, counting from 0 as polygons do)") {
    expect_error(with_mesh("normal_past_end.obj"),
                 {"normal_past_end.obj", "objects[0].mesh", "face 1", "normal 2", "1 normal"});
  }
  SUBCASE("texture coordinate 5 of 4, in the second face") {
    expect_error(with_mesh("uv_past_end.obj"), {"uv_past_end.obj", "objects[0].mesh", "face 1",
                                                "texture coordinate 5", "4 texture coordinates"});
  }
}

TEST_CASE(
    "scene shading: OBJ faces naming normals or texture coordinates a file does not have are refused") {
  // Every corner names vn 1 (or vt 1..4), but there is no vn (vt) line at all: as out of range as
  // normal 2 of 1 above. obj.cpp only uses (and so only checks) the indices when the file has
  // at least one vn (vt) line, so these files load as if the faces were plain "f 1 4 3 2".
  SUBCASE("f 1//1 ... with no vn line") {
    expect_error(with_mesh("names_missing_normal.obj"),
                 {"names_missing_normal.obj", "objects[0].mesh", "face 0", "normal 1"});
  }
  SUBCASE("f 1/1 ... with no vt line") {
    expect_error(with_mesh("names_missing_uv.obj"),
                 {"names_missing_uv.obj", "objects[0].mesh", "face 0", "texture coordinate 1"});
  }
}

TEST_CASE("scene shading: an OBJ \"vn nan 0 0\" is refused naming the line") {
  expect_error(with_mesh("vn_nan.obj"),
               {"vn_nan.obj", "objects[0].mesh", "line 7", "nan", "not a finite number"});
}

TEST_CASE(
    "scene shading: a NaN in a vn or vt line laid out with a tab or indented is refused too") {
  // OBJ separates with spaces or tabs, and tinyobjloader skips leading blanks; it reads "nan"
  // as 0. The NaN check in obj.cpp only looks at lines starting "v ", "vn " or "vt ".
  SUBCASE("vn<TAB>nan 0 0 on line 7") {
    expect_error(with_mesh("vn_tab_nan.obj"),
                 {"vn_tab_nan.obj", "objects[0].mesh", "line 7", "not a finite number"});
  }
  SUBCASE("  vt nan 1 on line 7") {
    expect_error(with_mesh("vt_indented_nan.obj"),
                 {"vt_indented_nan.obj", "objects[0].mesh", "line 7", "not a finite number"});
  }
}

TEST_CASE(
    "scene shading: a textured mesh whose OBJ has no vt is refused with a fix that can be made") {
  // "uv" beside "mesh" is refused ("give them there": vt lines), so the message for a textured
  // mesh without texture coordinates must point at the OBJ's vt lines, not at "uv".
  const std::string text = with_mesh("no_vt.obj", [](ojson& j) {
    j["objects"][0]["material"]["texture"] =
        ojson::parse(R"({"checker": {"squares": 2, "size": 4}})");
  });
  const std::string msg = error_of(text);
  INFO("message: " << msg);
  CHECK(has(msg, "bad.json"));
  CHECK(has(msg, "objects[0]"));
  CHECK(has(msg, "vt"));
  // The same for an OBJ whose vt cover only some faces: read as none, so the same refusal.
  const std::string msg2 = error_of(with_mesh("partial_uv.obj", [](ojson& j) {
    j["objects"][0]["material"]["texture"] =
        ojson::parse(R"({"checker": {"squares": 2, "size": 4}})");
  }));
  INFO("message 2: " << msg2);
  CHECK(has(msg2, "objects[0]"));
  CHECK(has(msg2, "vt"));
}

// ---------------------------------------------------------------------------------------------
// The command line: --shading and --interpolation

TEST_CASE(
    "scene shading: --shading and --interpolation are recorded in the trace as overrides, replacing the defaults") {
  Scratch dir("cli-record");
  spit(dir / "scene.json", base_scene().dump());  // says neither: both defaulted
  SUBCASE("without the options: defaults, no overrides") {
    Run r = pipetrace("trace " + quote(dir / "scene.json") + " -o " + quote(dir / "plain"), dir);
    INFO("stderr: " << r.err);
    REQUIRE(r.code == 0);
    ojson m = read_json(dir / "plain/trace.json");
    CHECK(m["defaults_applied"].value("shading", std::string()) == "flat");
    CHECK(m["defaults_applied"].value("interpolation", std::string()) == "affine");
    CHECK(m["overrides"] == ojson::object());
  }
  SUBCASE("with both") {
    Run r = pipetrace("trace " + quote(dir / "scene.json") +
                          " --shading phong --interpolation perspective -o " + quote(dir / "both"),
                      dir);
    INFO("stderr: " << r.err);
    REQUIRE(r.code == 0);
    ojson m = read_json(dir / "both/trace.json");
    CHECK(m["overrides"] ==
          ojson::parse(R"j({"shading": "phong (every object)", "interpolation": "perspective"})j"));
    CHECK_FALSE(m["defaults_applied"].contains("shading"));
    CHECK_FALSE(m["defaults_applied"].contains("interpolation"));
  }
}

TEST_CASE("scene shading: --shading reaches every object, even one that chose its own shading") {
  // The quad at z = 5 faces the camera; only an ambient light of 0.5. Its own "shading": "none"
  // draws the material colour (0.8, 0.4, 0.2) -> (204, 102, 51); --shading flat applies E24:
  // ka 1 x 0.5 x C = (0.4, 0.2, 0.1) -> (102, 51, 25.5). The quad spans x in [-1, 1] at z = 5,
  // xs = +-1 / (4/3 x 1 x 5) = +-0.15: pixels 16 +- 2.4 of 32, so pixel (16, 12) is inside.
  Scratch dir("cli-every");
  spit(dir / "scene.json", with([](ojson& j) {
         j["lights"] = ojson::parse(R"([{"type": "ambient", "intensity": [0.5, 0.5, 0.5]}])");
         j["objects"][0]["shading"] = "none";
         j["objects"][0]["material"] = ojson::parse(R"({"color": [0.8, 0.4, 0.2], "ka": 1})");
       }));
  Run own = pipetrace("render " + quote(dir / "scene.json") + " -o " + quote(dir / "own"), dir);
  INFO("stderr: " << own.err);
  REQUIRE(own.code == 0);
  Run flat = pipetrace(
      "render " + quote(dir / "scene.json") + " --shading flat -o " + quote(dir / "flat"), dir);
  INFO("stderr: " << flat.err);
  REQUIRE(flat.code == 0);
  Picture a = read_png(dir / "own/colour.png"), b = read_png(dir / "flat/colour.png");
  REQUIRE(a.w == 32);
  REQUIRE(b.w == 32);
  const int want_own[3] = {204, 102, 51}, want_flat[3] = {102, 51, 25};
  for (int c = 0; c < 3; ++c) {
    INFO("channel " << c);
    CHECK(std::abs(a.at(16, 12, c) - want_own[c]) <= 1);
    CHECK(std::abs(b.at(16, 12, c) - want_flat[c]) <= 1);
  }
}

TEST_CASE("scene shading: lessons/10-phong with --shading gouraud has no highlight") {
  // The tile y = 0, |x|, |z| <= 2, colour (0.2, 0.4, 0.8), ka 1, kd 0.6, ks 0.8, n 40; ambient
  // 0.1; a point light at (0, 1.5, 0); the eye at (0, 3, -4).
  // At every corner (+-2, 0, +-2): |L| = sqrt(4 + 2.25 + 4) = 3.2016, N.L = 1.5 / 3.2016 = 0.4685;
  // near corners: R = (-+0.6247, 0.4685, 0.6247) . V = (+-2, 3, -2)/sqrt(17) gives R.V = 0.341,
  // 0.341^40 < 1e-18; far corners: R.V < 0. So I = C (0.1 + 0.6 x 0.4685) = 0.3811 C at each
  // corner, red 0.0762 -> 19.4: Gouraud interpolates those, so no pixel's red exceeds 20
  // (the background's red is 0.05 -> 13).
  // Phong: the mirror point of the light, (0, 0, -4/3), has R.V = 1 and is in view (14.7 degrees
  // from the view axis, within atan(0.6) = 31): red = 0.2 (0.1 + 0.6 x 0.747) + 0.8 = 0.91 -> 232;
  // the pixel nearest it misses it by under 0.05 units, which costs less than 5%.
  Scratch dir("cli-phong");
  const std::string scene = quote(kSource + "/lessons/10-phong/scene.json");
  Run g = pipetrace("trace " + scene + " --shading gouraud -o " + quote(dir / "gouraud"), dir);
  INFO("stderr: " << g.err);
  REQUIRE(g.code == 0);
  Run p = pipetrace("render " + scene + " -o " + quote(dir / "phong"), dir);
  INFO("stderr: " << p.err);
  REQUIRE(p.code == 0);
  ojson m = read_json(dir / "gouraud/trace.json");
  CHECK(m["overrides"] == ojson::parse(R"j({"shading": "gouraud (every object)"})j"));
  auto max_red = [](const Picture& pic) {
    int best = 0;
    for (int j = 0; j < pic.h; ++j)
      for (int i = 0; i < pic.w; ++i) best = std::max(best, pic.at(i, j, 0));
    return best;
  };
  Picture gp = read_png(dir / "gouraud/colour.png"), pp = read_png(dir / "phong/colour.png");
  REQUIRE(gp.w == 160);
  REQUIRE(pp.w == 160);
  CHECK(max_red(gp) <= 20);
  CHECK(max_red(pp) >= 200);
}

TEST_CASE(
    "scene shading: lessons/11-perspective with --interpolation perspective maps the checker as a ray cast does") {
  // Ray-cast by hand: pixel centre (i + 1/2, j + 1/2) -> xs, ys (E15 inverted) -> the eye ray
  // N + xs (W/H) (h/D) U + ys (h/D) V -> where it meets the floor y = 0 -> (u, v) =
  // ((x + 4) / 8, (z + 1) / 21), linear over the floor's rectangle as its four uv corners say.
  // The default checker has 8 x 8 squares, 0.9 where floor(8u) + floor(8v) is even, else 0.1;
  // with "shading": "none" that is the pixel's colour. Pixels within 0.1 square of a square's
  // edge, or near the floor's edge, are not judged.
  Scratch dir("cli-persp");
  const std::string scene = quote(kSource + "/lessons/11-perspective/scene.json");
  Run p =
      pipetrace("trace " + scene + " --interpolation perspective -o " + quote(dir / "persp"), dir);
  INFO("stderr: " << p.err);
  REQUIRE(p.code == 0);
  Run a = pipetrace("render " + scene + " -o " + quote(dir / "affine"), dir);
  INFO("stderr: " << a.err);
  REQUIRE(a.code == 0);
  CHECK(read_json(dir / "persp/trace.json")["overrides"] ==
        ojson::parse(R"({"interpolation": "perspective"})"));

  const double W = 160, H = 120, h = 0.5, D = 1;
  const dvec3 eye(0, 1, -3), target(0, 0.4, 2), up(0, 1, 0);
  const dvec3 N = glm::normalize(target - eye), U = glm::normalize(glm::cross(up, N)),
              V = glm::cross(N, U);
  Picture pp = read_png(dir / "persp/colour.png"), ap = read_png(dir / "affine/colour.png");
  REQUIRE(pp.w == 160);
  REQUIRE(pp.h == 120);
  REQUIRE(ap.w == 160);
  auto shade_of = [](const Picture& pic, int i, int j) {  // 1 light, 0 dark, -1 neither
    int lo = 255, hi = 0;
    for (int c = 0; c < 3; ++c)
      lo = std::min(lo, pic.at(i, j, c)), hi = std::max(hi, pic.at(i, j, c));
    return lo >= 200 ? 1 : hi <= 50 ? 0 : -1;
  };
  auto clear_of_edge = [](double s) { return std::abs(s - std::round(s)) >= 0.1; };
  int judged = 0, persp_wrong = 0, affine_wrong = 0;
  for (int j = 0; j < 120; ++j)
    for (int i = 0; i < 160; ++i) {
      const double xs = 2 * (i + 0.5) / W - 1, ys = 1 - 2 * (j + 0.5) / H;
      const dvec3 d = N + xs * (W / H) * (h / D) * U + ys * (h / D) * V;
      if (d.y >= 0) continue;  // sky
      const double t = -eye.y / d.y;
      if (t < 1.05 || t > 39) continue;  // near the near or far plane (z_e = t: d's N part is 1)
      const dvec3 P = eye + t * d;
      const double u = (P.x + 4) / 8, v = (P.z + 1) / 21;
      if (u < 0.02 || u > 0.98 || v < 0.02 || v > 0.98) continue;
      if (!clear_of_edge(8 * u) || !clear_of_edge(8 * v)) continue;
      const int want = (int(std::floor(8 * u)) + int(std::floor(8 * v))) % 2 == 0 ? 1 : 0;
      ++judged;
      if (shade_of(pp, i, j) != want) ++persp_wrong;
      if (shade_of(ap, i, j) != want) ++affine_wrong;
    }
  INFO("judged " << judged << " pixels; perspective wrong at " << persp_wrong << ", affine at "
                 << affine_wrong);
  CHECK(judged > 3000);
  CHECK(persp_wrong == 0);
  // Affine interpolation over a floor running from depth 2 to 23 bends the squares far away
  // from where the ray cast puts them: a good fraction of the pixels must disagree.
  CHECK(affine_wrong * 20 > judged);
}

TEST_CASE(
    "scene shading: bench takes --shading and --interpolation, and bad values are refused on every command") {
  Scratch dir("cli-bench");
  const std::string scene = quote(kSource + "/lessons/10-phong/scene.json");
  Run b =
      pipetrace("bench " + scene + " --shading gouraud --interpolation perspective --runs 1", dir);
  INFO("stderr: " << b.err);
  CHECK(b.code == 0);
  CHECK(has(b.out, "pipetrace bench"));
  for (const std::string& cmd : {"render", "trace"}) {
    INFO("command " << cmd);
    Run s = pipetrace(cmd + " " + scene + " --shading toon -o " + quote(dir / "out"), dir);
    CHECK(s.code != 0);
    CHECK(has(s.err, "--shading"));
    CHECK(has(s.err, "toon"));
    Run i = pipetrace(cmd + " " + scene + " --interpolation linear -o " + quote(dir / "out"), dir);
    CHECK(i.code != 0);
    CHECK(has(i.err, "--interpolation"));
    CHECK(has(i.err, "linear"));
    CHECK_FALSE(fs::exists(dir.dir / "out"));
  }
  Run s = pipetrace("bench " + scene + " --shading toon --runs 1", dir);
  CHECK(s.code != 0);
  CHECK(has(s.err, "toon"));
}
