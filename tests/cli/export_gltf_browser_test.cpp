// The .glb of export-gltf parsed by an independent reader: three.js's GLTFLoader (Debian's
// libjs-three) in headless Chromium. It must parse without error, hold as many triangles as
// export-gltf reports, and carry one scale track per animated node.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "common/run_command.h"
#include "export_web_browser.h"

namespace {

namespace fs = std::filesystem;
using testing_common::runAugscope;

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) n |= std::uint8_t(bytes[i + 2]);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  return out;
}

// "... N nodes (A animated), M meshes, K materials, T triangles; ..." of export-gltf's line.
int reported(const std::string& line, const std::string& what) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(line, m, std::regex("(\\d+) " + what))) << line;
  return m.empty() ? -1 : std::stoi(m[1]);
}

TEST(ExportGltfBrowser, ThreeJsLoadsEveryTriangleAndTrack) {
  if (!fs::exists(export_web::chromiumBinary())) {
    AUGSCOPE_SKIP_UNLESS_CI(export_web::chromiumBinary().string() + " not found");
  }
  const fs::path dir = testing_common::freshDir("export_gltf_browser");
  auto r = runAugscope(
      {"augment", (testing_common::sourceDir() / "assets/examples/draped_engine.json").string(),
       "-n", "1", "--seed", "0", "--cache", testing_common::testCacheDir(), "--out",
       (dir / "run").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runAugscope({"export-gltf", (dir / "run").string(), "--all-steps", "--cache",
                   testing_common::testCacheDir(), "--out", (dir / "all.glb").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const int triangles = reported(r.out, "triangles"), animated = reported(r.out, "animated");
  ASSERT_GT(triangles, 1000);
  ASSERT_GT(animated, 10);

  const std::string three = "/usr/share/javascript/three/";
  std::ofstream(dir / "load.html")
      << "<!doctype html><html><body>loading<script src='file://" << three
      << "three.min.js'></script><script src='file://" << three
      << "examples/js/loaders/GLTFLoader.js'></script><script>\n"
      << "const b64 = '" << base64(testing_common::slurp(dir / "all.glb")) << "';\n"
      << R"JS(
const bytes = Uint8Array.from(atob(b64), c => c.charCodeAt(0));
new THREE.GLTFLoader().parse(bytes.buffer, '', gltf => {
  let triangles = 0, meshes = 0;
  gltf.scene.traverse(o => {
    if (!o.isMesh) return;
    meshes += 1;
    const g = o.geometry;
    triangles += (g.index ? g.index.count : g.attributes.position.count) / 3;
  });
  const tracks = gltf.animations.reduce((n, a) => n + a.tracks.length, 0);
  document.body.textContent = JSON.stringify({ok: true, triangles, meshes, tracks});
}, error => { document.body.textContent = JSON.stringify({ok: false, error: String(error)}); });
)JS"
      << "</script></body></html>\n";
  const auto dom = export_web::chromium("file://" + (dir / "load.html").string(),
                                        {"--dump-dom", "--virtual-time-budget=20000"});
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom.out, m, std::regex("\\{\"ok\".*\\}")))
      << dom.out.substr(0, 400);
  const nlohmann::json result = nlohmann::json::parse(m.str());
  ASSERT_TRUE(result["ok"].get<bool>()) << result;
  EXPECT_EQ(result["triangles"].get<int>(), triangles);
  EXPECT_EQ(result["tracks"].get<int>(), animated);  // one scale track per animated node
  fs::remove_all(dir);
}

}  // namespace
