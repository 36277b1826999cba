#include "beatsync/common/shm_ports.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "test_support.hpp"

namespace beatsync {
namespace {

namespace fs = std::filesystem;

void Touch(const fs::path& p) { std::ofstream(p) << std::string(4096, 'x'); }

TEST(StaleShmPorts, RemovesThePortsNoProcessMapsWithTheirMutexesAndKeepsTheMappedOnes) {
  const fs::path dir = fs::path(testing::WriteTempFile("keep", "")).parent_path();
  for (const char* f : {"fastrtps_port7413", "sem.fastrtps_port7413_mutex", "fastrtps_port7413_el", "fastrtps_port7415",
                        "sem.fastrtps_port7415_mutex", "fastrtps_6a1b2c", "fastrtps_port7413_sl", "fastrtps_port7663"})
    Touch(dir / f);
  // This process maps port 7415: it is in use.
  const int fd = open((dir / "fastrtps_port7415").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  void* m = mmap(nullptr, 4096, PROT_READ, MAP_SHARED, fd, 0);
  ASSERT_NE(m, MAP_FAILED);

  // Domain 0: ports 7400-7649 (7663 is domain 1's).
  const StaleShmPorts r = RemoveStaleShmPorts(0, dir.string());
  EXPECT_TRUE(r.not_checked.empty()) << r.not_checked;
  ASSERT_EQ(r.removed.size(), 1u);
  EXPECT_EQ(r.removed[0], "fastrtps_port7413");
  for (const char* gone : {"fastrtps_port7413", "sem.fastrtps_port7413_mutex", "fastrtps_port7413_el", "fastrtps_port7413_sl"})
    EXPECT_FALSE(fs::exists(dir / gone)) << gone;
  for (const char* kept : {"fastrtps_port7415", "sem.fastrtps_port7415_mutex", "fastrtps_6a1b2c", "keep", "fastrtps_port7663"})
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  munmap(m, 4096);
  close(fd);
  // Unmapped now: the next pass removes it too.
  EXPECT_EQ(RemoveStaleShmPorts(0, dir.string()).removed, std::vector<std::string>{"fastrtps_port7415"});
  EXPECT_EQ(RemoveStaleShmPorts(-1, dir.string()).removed, std::vector<std::string>{"fastrtps_port7663"});
}

TEST(StaleShmPorts, AMissingFolderIsReportedNotThrown) {
  const StaleShmPorts r = RemoveStaleShmPorts(-1, "/nonexistent/shm");
  EXPECT_TRUE(r.removed.empty());
  EXPECT_NE(r.not_checked.find("/nonexistent/shm"), std::string::npos) << r.not_checked;
}

}  // namespace
}  // namespace beatsync
