// viz::GlbBuilder: the container's framing checked byte by byte against the glTF 2.0
// specification, and its content read back by an independent reader (assimp's glTF importer).
#include "viz/glb_builder.h"

#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Importer.hpp>

#include <cstring>

namespace {

std::uint32_t u32(const std::string& bytes, size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | std::uint8_t(bytes[at + size_t(k)]);
  return v;
}

// A triangle and a line, a child node under a posed parent, and a scale track on the parent.
viz::GlbBuilder twoPrimitives() {
  viz::GlbBuilder glb;
  viz::GlbPrimitive triangle;
  triangle.positions = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  triangle.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  triangle.indices = {0, 1, 2};
  triangle.material = glb.addMaterial("red", {1, 0, 0, 1}, 0.0f, 0.8f, false);
  viz::GlbPrimitive line;
  line.lines = true;
  line.positions = {{0, 0, -1}, {0, 0, 3}};
  line.colors = {{0, 1, 0, 0.5f}, {0, 0, 1, 0.5f}};
  line.indices = {0, 1};
  line.material = glb.addMaterial("white", {1, 1, 1, 0.5f}, 0.0f, 0.8f, true);
  const int mesh = glb.addMesh("shape", {triangle, line});
  Eigen::Matrix4f X = Eigen::Matrix4f::Identity();
  X(0, 3) = 5;  // translated along x
  const int parent = glb.addNode("parent", -1, std::nullopt, X);
  glb.addNode("child", parent, mesh);
  glb.addScaleAnimation("steps", {{parent, {0.0f, 0.999f, 1.0f}, {1.0f, 1.0f, 0.0f}}});
  return glb;
}

TEST(GlbBuilder, FramingFollowsTheSpecification) {
  const std::string bytes = twoPrimitives().bytes();
  ASSERT_GE(bytes.size(), 28u);
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_EQ(u32(bytes, 4), 2u);
  EXPECT_EQ(u32(bytes, 8), bytes.size());
  const std::uint32_t json_length = u32(bytes, 12);
  EXPECT_EQ(bytes.substr(16, 4), "JSON");
  EXPECT_EQ(json_length % 4, 0u);
  const size_t bin_at = 20 + json_length;
  ASSERT_LE(bin_at + 8, bytes.size());
  const std::uint32_t bin_length = u32(bytes, bin_at);
  EXPECT_EQ(std::string(bytes.data() + bin_at + 4, 4), std::string("BIN\0", 4));
  EXPECT_EQ(bin_length % 4, 0u);
  EXPECT_EQ(bin_at + 8 + bin_length, bytes.size());

  const auto json = nlohmann::json::parse(bytes.substr(20, json_length));
  EXPECT_EQ(json["asset"]["version"], "2.0");
  EXPECT_EQ(json["buffers"][0]["byteLength"].get<size_t>(), bin_length);
  ASSERT_EQ(json["bufferViews"].size(), json["accessors"].size());
  // 3 (triangle: position, normal, indices) + 3 (line: position, colour, indices) + 2 (track)
  EXPECT_EQ(json["accessors"].size(), 8u);
  for (const auto& view : json["bufferViews"]) {
    EXPECT_EQ(view["byteOffset"].get<size_t>() % 4, 0u);
    EXPECT_LE(view["byteOffset"].get<size_t>() + view["byteLength"].get<size_t>(), bin_length);
  }
  const auto& position =
      json["accessors"][json["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<size_t>()];
  EXPECT_EQ(position["min"], nlohmann::json::array({0, 0, 0}));
  EXPECT_EQ(position["max"], nlohmann::json::array({1, 2, 0}));
  // The first view holds the triangle's positions as they were given.
  const float* p = reinterpret_cast<const float*>(bytes.data() + bin_at + 8);
  EXPECT_EQ(p[3], 1.0f);
  EXPECT_EQ(p[7], 2.0f);
  EXPECT_EQ(json["meshes"][0]["primitives"][1]["mode"], 1);
  EXPECT_EQ(json["materials"][1]["alphaMode"], "BLEND");
  // An animated node has no matrix; its parent's pose sits on a node of its own here.
  EXPECT_EQ(json["animations"][0]["channels"][0]["target"]["path"], "scale");
  EXPECT_EQ(twoPrimitives().bytes(), bytes);  // the same calls give the same bytes
}

TEST(GlbBuilder, AssimpReadsBackTheMeshesNodesAndTrack) {
  const std::string bytes = twoPrimitives().bytes();
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, "glb");
  ASSERT_TRUE(scene) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumMeshes, 2u);  // one per primitive
  const aiMesh& triangle = *scene->mMeshes[0];
  ASSERT_EQ(triangle.mNumVertices, 3u);
  EXPECT_EQ(triangle.mVertices[2].y, 2.0f);
  ASSERT_TRUE(triangle.HasNormals());
  EXPECT_EQ(triangle.mNormals[0].z, 1.0f);
  EXPECT_EQ(triangle.mNumFaces, 1u);
  const aiMesh& line = *scene->mMeshes[1];
  EXPECT_EQ(line.mPrimitiveTypes, unsigned(aiPrimitiveType_LINE));
  ASSERT_TRUE(line.HasVertexColors(0));
  EXPECT_EQ(line.mColors[0][1].b, 1.0f);
  const aiNode* parent = scene->mRootNode->FindNode("parent");
  ASSERT_TRUE(parent);
  EXPECT_EQ(parent->mTransformation.a4, 5.0f);
  const aiNode* child = scene->mRootNode->FindNode("child");
  ASSERT_TRUE(child);
  EXPECT_EQ(child->mParent, parent);
  EXPECT_EQ(child->mNumMeshes, 2u);
  ASSERT_EQ(scene->mNumAnimations, 1u);
  const aiNodeAnim& track = *scene->mAnimations[0]->mChannels[0];
  EXPECT_STREQ(track.mNodeName.C_Str(), "parent");
  ASSERT_EQ(track.mNumScalingKeys, 3u);
  EXPECT_EQ(track.mScalingKeys[2].mValue.x, 0.0f);
}

}  // namespace
