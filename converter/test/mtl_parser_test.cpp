#include "mtl_parser.h"

#include <gtest/gtest.h>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

TEST(ParseMtl, NamesWithSpacesColoursAndOpacity) {
  const MtlLibrary lib = parse_mtl("newmtl Material name with many, many spaces \nKd 0.2 0.3 0.4\nd 0.5\nTr 0.9\n"
                                   "newmtl grey\nKd 0.7\nTr 0.25\n",
                                   "a.mtl");
  ASSERT_EQ(lib.materials.size(), 2u);
  EXPECT_EQ(lib.materials[0].name, "Material name with many, many spaces");
  EXPECT_FLOAT_EQ(lib.materials[0].diffuse[2], 0.4f);
  EXPECT_FLOAT_EQ(lib.materials[0].opacity, 0.5f);  // `d` wins over `Tr`
  EXPECT_FLOAT_EQ(lib.materials[1].diffuse[1], 0.7f);
  EXPECT_FLOAT_EQ(lib.materials[1].opacity, 0.75f);
}

TEST(ParseMtl, DiffuseMapOptionsAndWindowsPaths) {
  const MtlLibrary lib = parse_mtl("newmtl a\nmap_Kd -o 0.5 0.5 -bm 1 -clamp on .\\tex\\my skin.jpg\n"
                                   "newmtl b\nmap_Kd -s 2 textures/b.png\n",
                                   "a.mtl");
  EXPECT_EQ(lib.materials[0].diffuseMap, "./tex/my skin.jpg");
  EXPECT_EQ(lib.materials[0].diffuseMapLine, 2u);
  EXPECT_EQ(lib.materials[1].diffuseMap, "textures/b.png");
}

TEST(ParseMtl, EmptyMaterialNameIsAName) {
  const MtlLibrary lib = parse_mtl("newmtl \nKd 0.8 0.8 0.8\n", "a.mtl");
  ASSERT_EQ(lib.materials.size(), 1u);
  EXPECT_EQ(lib.materials[0].name, "");
}

TEST(ParseMtl, ErrorsNameFileAndLine) {
  try {
    parse_mtl("# x\nKd 1 1 1\n", "a.mtl");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "a.mtl:2: 'Kd' before the first 'newmtl'");
  }
  EXPECT_THROW(parse_mtl("newmtl a\nKd 1 x 1\n", "a.mtl"), InputError);
  EXPECT_THROW(parse_mtl("newmtl a\nmap_Kd -bm 1\n", "a.mtl"), InputError);
}

}  // namespace
}  // namespace texmesh
