// Concurrent runs kept apart by their domains (domain_claim.hpp), a run
// whose ports reach the next domain holding that one too.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <unistd.h>

#include "domain_claim.hpp"

namespace resbed {
namespace {

namespace fs = std::filesystem;

/// Lock files in a folder of this test's own.
class DomainClaimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("resbed-domain-claim-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const char* old = std::getenv("XDG_RUNTIME_DIR");
    if (old != nullptr) saved_ = old;
    ::setenv("XDG_RUNTIME_DIR", dir_.c_str(), 1);
  }
  void TearDown() override {
    if (saved_) ::setenv("XDG_RUNTIME_DIR", saved_->c_str(), 1);
    else ::unsetenv("XDG_RUNTIME_DIR");
    fs::remove_all(dir_);
  }
  fs::path dir_;
  std::optional<std::string> saved_;
};

TEST_F(DomainClaimTest, ARunSpanningTwoDomainsHoldsBoth) {
  std::optional<DomainClaim> wide(DomainClaim::claim(50, 232, 2));
  EXPECT_EQ(wide->id(), 50);
  EXPECT_THROW(DomainClaim::claim(50), DomainInUse);
  EXPECT_THROW(DomainClaim::claim(51), DomainInUse);  // the one its ports reach into
  try {
    DomainClaim::claim(49, 232, 2);
    FAIL() << "domain 49 spanning into the held 50 was claimed";
  } catch (const DomainInUse& e) {
    EXPECT_NE(std::string(e.what()).find("domain 50 is in use by another resbed run"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("this run's ports reach into it from domain 49"), std::string::npos)
        << e.what();
  }
  // A free one is found around them, itself and its next free.
  const DomainClaim other = DomainClaim::claim(-1, 52, 2);
  EXPECT_TRUE(other.id() != 50 && other.id() != 51 && other.id() != 49) << other.id();
  wide.reset();  // released: both domains are free again
  EXPECT_NO_THROW(DomainClaim::claim(51));
  EXPECT_NO_THROW(DomainClaim::claim(50, 232, 2));
}

TEST_F(DomainClaimTest, ASpanPastTheLastDomainIsRefused) {
  EXPECT_THROW(DomainClaim::claim(232, 232, 2), Error);
  EXPECT_NO_THROW(DomainClaim::claim(231, 232, 2));
}

}  // namespace
}  // namespace resbed
