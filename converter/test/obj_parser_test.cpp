#include "obj_parser.h"

#include <gtest/gtest.h>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

// The error message for `text`, or "" when it parses.
std::string error_of(const std::string& text) {
  try {
    parse_obj(text, "in.obj");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseObj, NumberFormatsExportersWrite) {
  const ObjData d = parse_obj("v 1 2. 3.0\nv +1 +2. -3.0\nv 1e2 2.e1 3.1E2\nv 1e+2 .5 -2.e-1\nf 1 2 3\n", "in.obj");
  ASSERT_EQ(d.positions.size(), 12u);
  EXPECT_FLOAT_EQ(d.positions[1], 2.0f);
  EXPECT_FLOAT_EQ(d.positions[3], 1.0f);
  EXPECT_FLOAT_EQ(d.positions[8], 310.0f);
  EXPECT_FLOAT_EQ(d.positions[10], 0.5f);
  EXPECT_FLOAT_EQ(d.positions[11], -0.2f);
}

TEST(ParseObj, MalformedNumbersNameTheLine) {
  EXPECT_EQ(error_of("v 0 0 0\n\nv 1 2 3.1+e2\n"), "in.obj:3: malformed number '3.1+e2'");
  EXPECT_EQ(error_of("v 1 2 nan\n"), "in.obj:1: number 'nan' is not finite");
  EXPECT_EQ(error_of("v 1 2 -inf\n"), "in.obj:1: number '-inf' is not finite");
  EXPECT_EQ(error_of("v 1 2 1e39\n"), "in.obj:1: number '1e39' does not fit a 32-bit float");
  EXPECT_EQ(error_of("v 1 2 1e400\n"), "in.obj:1: number '1e400' is out of range");
  EXPECT_EQ(error_of("v 1 2\n"), "in.obj:1: a vertex needs 3 coordinates (4 with w, 6 with a colour), got 2");
}

TEST(ParseObj, FaceIndexForms) {
  const ObjData d = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                              "f 1/1/1 2/2/1 3/3/1\nf 1//1 2//1 3//1\nf 1/1 2/2 3/3\nf -3 -2 -1\n",
                              "in.obj");
  ASSERT_EQ(d.faces.size(), 4u);
  EXPECT_EQ(d.corners[0].texcoord, 0u);
  EXPECT_EQ(d.corners[0].normal, 0u);
  EXPECT_EQ(d.corners[3].texcoord, kNoIndex);
  EXPECT_EQ(d.corners[6].normal, kNoIndex);
  EXPECT_EQ(d.corners[9].position, 0u);  // -3 of 3 is the first
  EXPECT_EQ(d.corners[11].position, 2u);
}

TEST(ParseObj, IndexErrorsNameTheLine) {
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), "in.obj:4: vertex index 4 is out of range (the file has 3)");
  EXPECT_EQ(error_of("v 0 0 0\nf 0 1 1\n"), "in.obj:2: vertex index 0 is invalid (OBJ indices start at 1)");
  EXPECT_EQ(error_of("v 0 0 0\nf -2 1 1\n"), "in.obj:2: relative vertex index -2 points before the first vertex (1 defined so far)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2 3\n"),
            "in.obj:4: face corners mix different forms (v, v/vt, v//vn, v/vt/vn) in '2'");
  EXPECT_EQ(error_of("v 0 0 0\nf 1 1\n"), "in.obj:2: a face needs at least 3 corners, got 2");
  EXPECT_EQ(error_of("v 0 0 0\nf 1 x 1\n"), "in.obj:2: malformed vertex index 'x'");
  EXPECT_EQ(error_of("v 0 0 0\nf 1 99999999999 1\n"), "in.obj:2: vertex index 99999999999 is out of range");
}

TEST(ParseObj, ForwardReferencesAreAllowed) {
  const ObjData d = parse_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "in.obj");
  EXPECT_EQ(d.faces.size(), 1u);
}

TEST(ParseObj, VertexColoursKeptOnlyWhenEveryVertexHasOne) {
  const ObjData all = parse_obj("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n", "in.obj");
  ASSERT_EQ(all.colors.size(), 9u);
  EXPECT_FLOAT_EQ(all.colors[4], 1.0f);
  const ObjData some = parse_obj("v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "in.obj");
  EXPECT_TRUE(some.colors.empty());
  ASSERT_FALSE(some.notices.empty());
  EXPECT_NE(some.notices[0].find("vertex colours dropped"), std::string::npos);
}

TEST(ParseObj, MaterialsGroupsAndSmoothing) {
  const ObjData d = parse_obj("mtllib a b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl  Hard Shiny Plastic \n"
                              "s off\nf 1 2 3\ng part\nusemtl\ns 2\nf 1 2 3\n",
                              "in.obj");
  ASSERT_EQ(d.faces.size(), 3u);
  EXPECT_EQ(d.libraries[0].name, "a b.mtl");
  EXPECT_EQ(d.faces[0].material, 0u);
  EXPECT_EQ(d.materialNames[d.faces[1].material], "Hard Shiny Plastic");
  EXPECT_EQ(d.faces[2].material, 0u);  // an empty name is the default material's
  EXPECT_EQ(d.faces[0].smoothing, 1u);
  EXPECT_EQ(d.faces[1].smoothing, 0u);
  EXPECT_EQ(d.faces[2].smoothing, 2u);
}

TEST(ParseObj, LineContinuationAndCrlfAndComments) {
  const ObjData d = parse_obj("v 0 0 0 # origin\r\nv 1 0 \\\r\n 0\r\nv 0 1 0\r\nf 1 2 \\\n3\r\n# end", "in.obj");
  EXPECT_EQ(d.positions.size(), 9u);
  EXPECT_EQ(d.faces.size(), 1u);
  EXPECT_EQ(d.faces[0].line, 5u);
}

TEST(ParseObj, PointsAndLinesAreCountedNotConverted) {
  const ObjData d = parse_obj("v 0 0 0\nv 1 0 0\np 1 2\nl 1 2\nl 2 1\n", "in.obj");
  EXPECT_EQ(d.pointElements, 1u);
  EXPECT_EQ(d.lineElements, 2u);
  EXPECT_TRUE(d.faces.empty());
}

TEST(ParseObj, BinaryDataIsRejected) {
  EXPECT_EQ(error_of(std::string("v 0 0 0\nv \0 1", 12)), "in.obj:2: contains a NUL byte (binary data, not OBJ text)");
}

TEST(ParseObj, PolygonCornerLimit) {
  std::string text = "v 0 0 0\nf";
  for (int i = 0; i < 5000; ++i) text += " 1";
  EXPECT_EQ(error_of(text), "in.obj:2: face has more than 4096 corners");
}

}  // namespace
}  // namespace texmesh
