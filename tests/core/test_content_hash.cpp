// SHA-256 against the FIPS 180-4 example vectors and CMake's own file(SHA256) of an example file, and the
// environment content hash: blind to formatting, sensitive to any change of the home.
#include <carepath/core/content_hash.hpp>
#include <carepath/core/environment_io.hpp>

#include "../common/fixtures.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace carepath;

TEST(ContentHash, Sha256OfTheStandardsExamples) {
  EXPECT_EQ(core::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(core::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(core::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(core::sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Padding into one block (55 bytes) and into a second (56, 63, 64): the example above covers two blocks.
  EXPECT_NE(core::sha256_hex(std::string(55, 'x')), core::sha256_hex(std::string(56, 'x')));
  EXPECT_NE(core::sha256_hex(std::string(63, 'x')), core::sha256_hex(std::string(64, 'x')));
}

TEST(ContentHash, Sha256OfAFileAgreesWithCMake) {
  const std::string bytes = core::read_file(CAREPATH_EXAMPLES_DIR "/environments/bungalow.json");
  EXPECT_EQ(core::sha256_hex(bytes), CAREPATH_BUNGALOW_SHA256);  // file(SHA256 ...) at configure time
}

TEST(ContentHash, EnvironmentHashIgnoresFormattingAndSeesEveryChange) {
  const auto env = test::example_environment();
  const std::string hash = core::environment_content_hash(env);
  EXPECT_EQ(hash.size(), 64u);
  // The same home written out and read back (other formatting, same content).
  const auto again = core::parse_environment(core::environment_to_json(env), "again").environment;
  EXPECT_EQ(core::environment_content_hash(again), hash);
  // One edge's risk level changed: another hash.
  std::string text = core::read_file(CAREPATH_EXAMPLES_DIR "/environments/bungalow.json");
  const auto at = text.find("\"ML\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 4, "\"VH\"");
  const auto changed = core::parse_environment(text, "changed").environment;
  EXPECT_NE(core::environment_content_hash(changed), hash);
}
