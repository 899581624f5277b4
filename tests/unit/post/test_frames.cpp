// The reader of Peridot's output (post/frames.*): round trip with output/vtu.*, and the errors
// for missing, corrupt and truncated files.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "peridot/core/error.hpp"
#include "peridot/output/vtu.hpp"
#include "peridot/post/frames.hpp"

namespace fs = std::filesystem;
using namespace peridot;

namespace {

class FramesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           (std::string("peridot_frames_") +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "fields");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes a frame of n nodes whose values depend on `seed`, and returns what it wrote.
  void write_frame(const std::string& name, std::size_t n, int seed) {
    x_.resize(3 * n);
    u_.resize(3 * n);
    dmg_.resize(n);
    blk_.resize(n);
    id_.resize(n);
    flag_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        x_[3 * i + c] = 0.001 * static_cast<double>(i) + c + 1e-17 * seed;
        u_[3 * i + c] = -1.0 / (1.0 + static_cast<double>(i + c + seed));
      }
      dmg_[i] = static_cast<double>((i * 7 + static_cast<std::size_t>(seed)) % 11) / 10.0;
      blk_[i] = static_cast<std::int32_t>(i % 3) - 1;
      id_[i] = static_cast<std::int64_t>(i) * 4000000000LL + seed;
      flag_[i] = static_cast<std::uint8_t>(i % 256);
    }
    output::write_vtu(dir_ / name, n, x_.data(), arrays());
  }
  std::vector<output::PointArray> arrays() const {
    return {{"displacement", 3, u_.data()},
            {"damage", 1, dmg_.data()},
            {"block", 1, blk_.data()},
            {"id", 1, id_.data()},
            {"flag", 1, flag_.data()}};
  }

  fs::path dir_;
  std::vector<double> x_, u_, dmg_;
  std::vector<std::int32_t> blk_;
  std::vector<std::int64_t> id_;
  std::vector<std::uint8_t> flag_;
};

// The message of the InputError that f throws (fails the test if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

}  // namespace

TEST_F(FramesTest, RoundTripThroughTheWriter) {
  output::PvdWriter pvd(dir_ / "fields.pvd");
  const std::vector<double> times = {0.0, 1.25e-7, 3.0000000000000004e-5};
  for (std::size_t k = 0; k < times.size(); ++k) {
    write_frame("fields/step_" + std::to_string(k) + ".vtu", 1000 + k, static_cast<int>(k));
    pvd.add(times[k], "fields/step_" + std::to_string(k) + ".vtu");
  }
  const auto frames = post::read_pvd(dir_);  // the folder: reads fields.pvd
  ASSERT_EQ(frames.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(frames[k].time, times[k]);  // written with 17 digits: exact
    EXPECT_EQ(frames[k].file, dir_ / ("fields/step_" + std::to_string(k) + ".vtu"));
  }
  EXPECT_EQ(post::read_pvd(dir_ / "fields.pvd").size(), 3u);

  // The last frame written is frame 2: its arrays are still in the fixture's vectors.
  const post::Frame f = post::read_vtu(frames[2].file);
  ASSERT_EQ(f.num_points, 1002u);
  EXPECT_EQ(f.points, x_);
  EXPECT_EQ(f.names(), (std::vector<std::string>{"displacement", "damage", "block", "id", "flag"}));
  EXPECT_EQ(f.components("displacement"), 3);
  EXPECT_EQ(f.doubles("displacement"), u_);
  EXPECT_EQ(f.doubles("damage"), dmg_);
  const auto blk = f.integers("block");
  const auto id = f.integers("id");
  const auto flag = f.integers("flag");
  for (std::size_t i = 0; i < f.num_points; ++i) {
    EXPECT_EQ(blk[i], blk_[i]);
    EXPECT_EQ(id[i], id_[i]);
    EXPECT_EQ(flag[i], flag_[i]);
  }
  EXPECT_EQ(f.doubles("block")[0], -1.0);

  // Only some arrays.
  const post::Frame g = post::read_vtu(frames[2].file, {"damage"});
  EXPECT_EQ(g.names(), std::vector<std::string>{"damage"});
  EXPECT_EQ(g.doubles("damage"), dmg_);
  EXPECT_EQ(g.points, x_);
}

TEST_F(FramesTest, ReadsAnEmptyFrame) {
  // A frame of zero points is legal.
  write_frame("fields/empty.vtu", 0, 0);
  const post::Frame f = post::read_vtu(dir_ / "fields/empty.vtu");
  EXPECT_EQ(f.num_points, 0u);
  EXPECT_TRUE(f.has("damage"));
  EXPECT_TRUE(f.doubles("damage").empty());
}

TEST_F(FramesTest, ErrorsNameTheFileAndWhatWasExpected) {
  // No index.
  std::string msg = error_of([&] { post::read_pvd(dir_); });
  EXPECT_NE(msg.find("fields.pvd"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;

  // An index that is not XML, and one that is not a collection.
  output::write_atomically(dir_ / "fields.pvd", "<VTKFile type=\"Collection\">\n<Collection>\n");
  msg = error_of([&] { post::read_pvd(dir_); });
  EXPECT_NE(msg.find("fields.pvd:3: not valid XML"), std::string::npos) << msg;
  output::write_atomically(dir_ / "fields.pvd", "<VTKFile type=\"UnstructuredGrid\"/>\n");
  msg = error_of([&] { post::read_pvd(dir_); });
  EXPECT_NE(msg.find("expected a <VTKFile type=\"Collection\">"), std::string::npos) << msg;
  output::write_atomically(
      dir_ / "fields.pvd",
      "<VTKFile type=\"Collection\">\n<Collection>\n<DataSet timestep=\"1e-6x\" "
      "file=\"a.vtu\"/>\n</Collection></VTKFile>\n");
  msg = error_of([&] { post::read_pvd(dir_); });
  EXPECT_NE(msg.find("fields.pvd:3: <DataSet timestep=\"1e-6x\">: expected a number"),
            std::string::npos)
      << msg;
  output::write_atomically(dir_ / "fields.pvd",
                           "<VTKFile type=\"Collection\">\n<Collection>\n<DataSet timestep=\"0\"/>"
                           "\n</Collection></VTKFile>\n");
  msg = error_of([&] { post::read_pvd(dir_); });
  EXPECT_NE(msg.find("<DataSet> has no 'file' attribute"), std::string::npos) << msg;

  // A frame that is missing.
  msg = error_of([&] { post::read_vtu(dir_ / "fields/nope.vtu"); });
  EXPECT_NE(msg.find("cannot open '" + (dir_ / "fields/nope.vtu").string() + "'"),
            std::string::npos)
      << msg;

  // A truncated frame: every cut inside the binary data is caught, none crashes.
  write_frame("fields/a.vtu", 50, 1);
  const fs::path a = dir_ / "fields/a.vtu";
  std::ifstream in(a, std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t data_start = whole.find("_", whole.find("<AppendedData")) + 1;
  for (std::size_t cut :
       {whole.size() - 40, data_start + 100, data_start + 3, data_start - 1, std::size_t{20}}) {
    std::ofstream(a, std::ios::binary | std::ios::trunc)
        .write(whole.data(), static_cast<std::streamsize>(cut));
    msg = error_of([&] { post::read_vtu(a); });
    EXPECT_NE(msg.find(a.string()), std::string::npos) << msg;
  }
  std::ofstream(a, std::ios::binary | std::ios::trunc)
      .write(whole.data(), static_cast<std::streamsize>(whole.size() - 40));
  msg = error_of([&] { post::read_vtu(a); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  // A block size that disagrees with the header.
  std::string bad = whole;
  bad[data_start] = static_cast<char>(bad[data_start] + 8);
  std::ofstream(a, std::ios::binary | std::ios::trunc)
      .write(bad.data(), static_cast<std::streamsize>(bad.size()));
  msg = error_of([&] { post::read_vtu(a); });
  EXPECT_NE(msg.find("DataArray 'displacement': its block holds"), std::string::npos) << msg;

  // A NumberOfPoints beyond what the file holds (fuzzing found these): refused before the
  // arrays are allocated, and without overflowing the size of a block (24 × 7.7e17 > 2^64).
  for (const char* points : {"99999999999", "768614336404564651"}) {
    std::string big = whole;
    const std::string from = "NumberOfPoints=\"50\"";
    big.replace(big.find(from), from.size(), std::string("NumberOfPoints=\"") + points + "\"");
    std::ofstream(a, std::ios::binary | std::ios::trunc)
        .write(big.data(), static_cast<std::streamsize>(big.size()));
    msg = error_of([&] { post::read_vtu(a); });
    EXPECT_NE(
        msg.find(std::string("DataArray 'displacement' (") + points + " points × 3 × 8 bytes"),
        std::string::npos)
        << msg;
    EXPECT_NE(msg.find("runs past the end of the file"), std::string::npos) << msg;
  }

  // A missing array.
  write_frame("fields/a.vtu", 50, 1);
  msg = error_of([&] { post::read_vtu(a, {"damage", "velocity"}); });
  EXPECT_NE(msg.find("no point array 'velocity' (it has: displacement, damage, block, id, flag)"),
            std::string::npos)
      << msg;
  msg = error_of([&] { post::read_vtu(a).doubles("velocity"); });
  EXPECT_NE(msg.find(a.string() + ": no point array 'velocity'"), std::string::npos) << msg;
  msg = error_of([&] { post::read_vtu(a).integers("damage"); });
  EXPECT_NE(msg.find("'damage' is Float64, expected an integer array"), std::string::npos) << msg;
}

TEST_F(FramesTest, PiecesOfADistributedFrameReadAsOneFrame) {
  // Three pieces, as three ranks write them (the second owns no node), and their index.
  const std::vector<std::size_t> sizes = {7, 0, 12};
  std::vector<double> x, u, dmg;
  std::vector<std::int64_t> blk, id, flag;
  std::vector<std::string> pieces;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    pieces.push_back("step_00000005_p000" + std::to_string(k) + ".vtu");
    write_frame("fields/" + pieces.back(), sizes[k], static_cast<int>(k) + 1);
    x.insert(x.end(), x_.begin(), x_.end());
    u.insert(u.end(), u_.begin(), u_.end());
    dmg.insert(dmg.end(), dmg_.begin(), dmg_.end());
    blk.insert(blk.end(), blk_.begin(), blk_.end());
    id.insert(id.end(), id_.begin(), id_.end());
    flag.insert(flag.end(), flag_.begin(), flag_.end());
  }
  output::write_pvtu(dir_ / "fields/step_00000005.pvtu", arrays(), pieces);
  output::PvdWriter pvd(dir_ / "fields.pvd");
  pvd.add(2.5e-6, "fields/step_00000005.pvtu");

  const auto frames = post::read_pvd(dir_);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].time, 2.5e-6);
  EXPECT_EQ(frames[0].file, dir_ / "fields/step_00000005.pvtu");
  const post::Frame f = post::read_frame(frames[0].file);
  EXPECT_EQ(f.file, frames[0].file);
  ASSERT_EQ(f.num_points, 19u);
  EXPECT_EQ(f.points, x);
  EXPECT_EQ(f.names(), (std::vector<std::string>{"displacement", "damage", "block", "id", "flag"}));
  EXPECT_EQ(f.components("displacement"), 3);
  EXPECT_EQ(f.array("block").type, post::ScalarType::Int32);
  EXPECT_EQ(f.array("id").type, post::ScalarType::Int64);
  EXPECT_EQ(f.array("flag").type, post::ScalarType::UInt8);
  EXPECT_EQ(f.doubles("displacement"), u);
  EXPECT_EQ(f.doubles("damage"), dmg);
  EXPECT_EQ(f.integers("block"), blk);
  EXPECT_EQ(f.integers("id"), id);
  EXPECT_EQ(f.integers("flag"), flag);

  // Only some arrays.
  const post::Frame g = post::read_frame(frames[0].file, {"id", "damage"});
  EXPECT_EQ(g.names(), (std::vector<std::string>{"damage", "id"}));
  EXPECT_EQ(g.doubles("damage"), dmg);
  EXPECT_EQ(g.integers("id"), id);
  EXPECT_EQ(g.points, x);

  // read_frame reads a .vtu as read_vtu does.
  const post::Frame h = post::read_frame(dir_ / "fields" / pieces[2]);
  EXPECT_EQ(h.num_points, 12u);
  EXPECT_EQ(h.doubles("damage"), dmg_);

  // The index declares each array as the pieces have it, and the pieces in rank order.
  std::ifstream in(dir_ / "fields/step_00000005.pvtu");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* line :
       {"<VTKFile type=\"PUnstructuredGrid\"",
        "<PDataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\"/>",
        "<PDataArray type=\"Int32\" Name=\"block\" NumberOfComponents=\"1\"/>",
        "<PDataArray type=\"Int64\" Name=\"id\" NumberOfComponents=\"1\"/>",
        "<PDataArray type=\"UInt8\" Name=\"flag\" NumberOfComponents=\"1\"/>",
        "<PPoints>\n      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>",
        "<Piece Source=\"step_00000005_p0000.vtu\"/>\n    <Piece "
        "Source=\"step_00000005_p0001.vtu\"/>\n    <Piece Source=\"step_00000005_p0002.vtu\"/>"})
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
}

TEST_F(FramesTest, ABadPieceIsAnErrorNamingIt) {
  std::vector<std::string> pieces;
  for (int k = 0; k < 3; ++k) {
    pieces.push_back("s_p000" + std::to_string(k) + ".vtu");
    write_frame("fields/" + pieces.back(), 20, k);
  }
  const fs::path index = dir_ / "fields/s.pvtu";
  output::write_pvtu(index, arrays(), pieces);
  const fs::path p1 = dir_ / "fields" / pieces[1];
  ASSERT_EQ(post::read_frame(index).num_points, 60u);

  // Missing.
  fs::rename(p1, dir_ / "moved.vtu");
  std::string msg = error_of([&] { post::read_frame(index); });
  EXPECT_NE(msg.find(index.string() + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("piece 1 '" + p1.string() + "': does not exist"), std::string::npos) << msg;
  msg = error_of([&] { post::read_frame(index, {"damage"}); });
  EXPECT_NE(msg.find("piece 1 '" + p1.string() + "': does not exist"), std::string::npos) << msg;

  // Truncated.
  std::ifstream in(dir_ / "moved.vtu", std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(p1, std::ios::binary | std::ios::trunc)
      .write(whole.data(), static_cast<std::streamsize>(whole.size() - 30));
  msg = error_of([&] { post::read_frame(index); });
  EXPECT_NE(msg.find("piece 1 '" + p1.string() + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  // A piece whose arrays disagree with the index: another type, an array missing.
  std::vector<std::int64_t> blk64(blk_.begin(), blk_.end());
  auto a = arrays();
  a[2].data = blk64.data();
  output::write_vtu(p1, 20, x_.data(), a);
  msg = error_of([&] { post::read_frame(index); });
  EXPECT_NE(msg.find("piece 1 '" + p1.string() +
                     "': array 'block' is Int64 with 1 components, the index lists Int32 with 1"),
            std::string::npos)
      << msg;
  a.pop_back();
  output::write_vtu(p1, 20, x_.data(), a);
  msg = error_of([&] { post::read_frame(index); });
  EXPECT_NE(msg.find("piece 1 '" + p1.string() +
                     "': has the arrays (displacement, damage, block, id), the index lists "
                     "(displacement, damage, block, id, flag)"),
            std::string::npos)
      << msg;
  msg = error_of([&] { post::read_frame(index, {"flag"}); });
  EXPECT_NE(msg.find("piece 1 '" + p1.string() + "': "), std::string::npos) << msg;
  EXPECT_NE(msg.find("no point array 'flag'"), std::string::npos) << msg;

  // An array the index does not list, and an index that is not one.
  msg = error_of([&] { post::read_frame(index, {"velocity"}); });
  EXPECT_NE(msg.find(index.string() + ": no point array 'velocity' (it has: displacement, damage, "
                                      "block, id, flag)"),
            std::string::npos)
      << msg;
  output::write_atomically(dir_ / "fields/wrong.pvtu", "<VTKFile type=\"UnstructuredGrid\"/>\n");
  msg = error_of([&] { post::read_frame(dir_ / "fields/wrong.pvtu"); });
  EXPECT_NE(msg.find("expected a <VTKFile type=\"PUnstructuredGrid\">"), std::string::npos) << msg;
  msg = error_of([&] { post::read_frame(dir_ / "fields/nope.pvtu"); });
  EXPECT_NE(msg.find("cannot open '" + (dir_ / "fields/nope.pvtu").string() + "'"),
            std::string::npos)
      << msg;
}
