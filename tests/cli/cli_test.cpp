// End-to-end tests of the reorient command-line tool: exit codes, JSON fields, messages.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

struct Run {
  int status;
  std::string out;  ///< stdout and stderr together
};

Run run(const std::string& args, bool merge_stderr = true) {
  const std::string cmd = std::string("cd '") + REORIENT_SOURCE_DIR + "' && '" + REORIENT_CLI + "' " + args +
                          (merge_stderr ? " 2>&1" : " 2>/dev/null");
  Run r{-1, {}};
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Width and height from a PNG file's IHDR chunk (0, 0 when it is not a PNG): this test does not link
/// OpenCV, so it checks the header that cv::imread relies on (the trials tests read plots back with it).
std::pair<std::uint32_t, std::uint32_t> png_size(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  if (b.size() < 33 || !std::equal(sig, sig + 8, b.begin()) || std::string(b.begin() + 12, b.begin() + 16) != "IHDR")
    return {0, 0};
  const auto be32 = [&](std::size_t i) {
    return (std::uint32_t(b[i]) << 24) | (std::uint32_t(b[i + 1]) << 16) | (std::uint32_t(b[i + 2]) << 8) | b[i + 3];
  };
  return {be32(16), be32(20)};
}

}  // namespace

TEST_CASE("analyze --json prints the documented fields", "[cli]") {
  const Run r = run("analyze examples/maps/spl_current.geojson --json", false);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("rotation_order") == 2);
  REQUIRE(j.at("center").is_array());
  CHECK(std::abs(j.at("center")[0].get<double>()) < 1e-6);
  CHECK(j.at("rotation_angles").size() == 2);
  CHECK(std::abs(j.at("rotation_angles")[1].get<double>() - M_PI) < 1e-12);
  REQUIRE(j.at("mirror_axes").size() == 2);
  CHECK(j.at("mirror_axes")[0].contains("point"));
  CHECK(j.at("mirror_axes")[0].contains("angle"));
  CHECK(j.at("tolerance").get<double>() > 0);
  CHECK(j.at("residual").get<double>() <= j.at("tolerance").get<double>());
  CHECK(j.at("elements").get<int>() > 10);
}

TEST_CASE("analyze: centre is null without rotational symmetry, tolerance is honoured", "[cli]") {
  const Run r = run("analyze examples/maps/l_room.wkt --json --tolerance 0.02", false);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("rotation_order") == 1);
  CHECK(j.at("center").is_null());
  CHECK(j.at("tolerance").get<double>() == Approx(0.02));
}

TEST_CASE("analyze --json lists the nearest misses above the order found", "[cli]") {
  const auto dir = std::filesystem::temp_directory_path() / "reorient_cli_misses";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "rectangle.wkt");
    f << "POLYGON ((-5 -5.15, 5 -5.15, 5 5.15, -5 5.15, -5 -5.15))\n";
  }
  const Run r = run("analyze '" + (dir / "rectangle.wkt").string() + "' --json --tolerance 0.1", false);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("rotation_order") == 2);
  CHECK(j.at("mirror_axes").size() == 2);
  bool quarter_turn = false;
  for (const auto& m : j.at("nearest_misses")) {
    REQUIRE(m.contains("kind"));
    REQUIRE(m.contains("residual"));
    if (m.at("kind") == "rotation" && m.at("order") == 4) quarter_turn = m.at("residual").get<double>() > 0.1;
  }
  CHECK(quarter_turn);
  CHECK(j.at("nearest_miss").at("rotation_order") == 4);
}

TEST_CASE("analyze --coverage reports each element's coverage and what it leaves unmatched", "[cli]") {
  const auto dir = std::filesystem::temp_directory_path() / "reorient_cli_coverage";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "hall_with_desk.wkt");
    f << "LINESTRING (-5 -5, 5 -5, 5 5, -5 5, -5 -5)\nPOLYGON ((2 1.2, 3 1.2, 3 1.8, 2 1.8, 2 1.2))\n";
  }
  const std::string map = "'" + (dir / "hall_with_desk.wkt").string() + "' --json --tolerance 0.05";
  const Run strict = run("analyze " + map, false);
  REQUIRE(strict.status == 0);
  CHECK(nlohmann::json::parse(strict.out).at("rotation_order") == 1);
  const Run r = run("analyze " + map + " --coverage 0.85", false);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("rotation_order") == 4);
  REQUIRE(j.at("group_elements").size() == 7);
  for (const auto& e : j.at("group_elements")) {
    CHECK(e.at("coverage").get<double>() > 0.85);
    REQUIRE_FALSE(e.at("mismatches").empty());
    const auto& desk = e.at("mismatches")[0];
    CHECK(std::abs(desk.at("x").get<double>() - 2.5) < 0.2);
    CHECK(std::abs(desk.at("y").get<double>() - 1.5) < 0.2);
    CHECK(desk.contains("extent_m"));
    CHECK(desk.contains("fraction"));
  }
  CHECK(run("analyze " + map + " --coverage 1.5").status == 2);
  const Run wide = run("analyze '" + (dir / "hall_with_desk.wkt").string() + "' --tolerance 100");
  CHECK(wide.status == 2);
  CHECK_THAT(wide.out, Catch::Contains("not smaller than the map"));
  // The picture of it.
  const auto png = dir / "hall_with_desk.png";
  std::filesystem::remove(png);
  REQUIRE(run("analyze " + map + " --coverage 0.85 --plot '" + png.string() + "'", false).status == 0);
  CHECK(png_size(png).first == 900);
  CHECK(run("analyze " + map + " --plot /nonexistent/dir/x.png").status == 2);
}

TEST_CASE("analyze: human-readable report names the group", "[cli]") {
  const Run r = run("analyze examples/maps/hexagon_arena.geojson");
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("C_6") && Catch::Contains("rotation order: 6"));
}

TEST_CASE("bad input exits 2 with a message naming the problem", "[cli]") {
  const Run missing = run("analyze does/not/exist.wkt");
  CHECK(missing.status == 2);
  CHECK_THAT(missing.out, Catch::Contains("does/not/exist.wkt"));
  const Run tol = run("analyze examples/maps/l_room.wkt --tolerance -3");
  CHECK(tol.status == 2);
  CHECK_THAT(tol.out, Catch::Contains("tolerance"));
  const Run ext = run("analyze README.md");
  CHECK(ext.status == 2);
  CHECK_THAT(ext.out, Catch::Contains("README.md"));
  const Run no_cmd = run("");
  CHECK(no_cmd.status == 2);
  const Run no_map = run("analyze");
  CHECK(no_map.status == 2);
  CHECK_THAT(no_map.out, Catch::Contains("MAP"));
}

TEST_CASE("--help explains every option", "[cli]") {
  const Run top = run("--help");
  CHECK(top.status == 0);
  CHECK_THAT(top.out, Catch::Contains("analyze"));
  const Run sub = run("analyze --help");
  CHECK(sub.status == 0);
  CHECK_THAT(sub.out, Catch::Contains("--tolerance") && Catch::Contains("--json") && Catch::Contains("--max-order"));
}

TEST_CASE("trials --list names the built-in scenarios and bad trials input exits 2", "[cli]") {
  const Run list = run("trials --list", false);
  REQUIRE(list.status == 0);
  CHECK_THAT(list.out, Catch::Contains("wrong-side-head\n") && Catch::Contains("wrong-side-head-goal-known") &&
                           Catch::Contains("correct-start"));
  const Run nope = run("trials --scenario nope");
  CHECK(nope.status == 2);
  CHECK_THAT(nope.out, Catch::Contains("nope") && Catch::Contains("correct-start"));
  const Run zero = run("trials --scenario correct-start --trials 0");
  CHECK(zero.status == 2);
  CHECK_THAT(zero.out, Catch::Contains("--trials"));
  const Run help = run("trials --help");
  CHECK(help.status == 0);
  CHECK_THAT(help.out, Catch::Contains("--scenario") && Catch::Contains("--trials") && Catch::Contains("--seed") &&
                           Catch::Contains("--room-seed") && Catch::Contains("--room-image") && Catch::Contains("--threads") && Catch::Contains("--json") &&
                           Catch::Contains("--list"));
}

TEST_CASE("trials --features fuses the teammates' ball and refuses unknown features", "[cli]") {
  const Run ball = run("trials --scenario wrong-side-head --trials 1 --conditions ideal --features room,ball --json", false);
  REQUIRE(ball.status == 0);
  CHECK(nlohmann::json::parse(ball.out).at("features") == nlohmann::json::array({"room", "ball"}));
  const Run room = run("trials --scenario wrong-side-head --trials 1 --conditions ideal --json", false);
  REQUIRE(room.status == 0);
  CHECK(nlohmann::json::parse(room.out).at("features") == nlohmann::json::array({"room"}));
  const Run sonar = run("trials --scenario wrong-side-head --trials 1 --features room,sonar");
  CHECK(sonar.status == 2);
  CHECK_THAT(sonar.out, Catch::Contains("--features") && Catch::Contains("sonar"));
  const Run alone = run("trials --scenario wrong-side-head --trials 1 --features ball");
  CHECK(alone.status == 2);
  CHECK_THAT(alone.out, Catch::Contains("--features") && Catch::Contains("room"));
}

TEST_CASE("trials --shard K/N parts merge into the whole batch's JSON", "[cli][merge]") {
  const std::string batch = "trials --scenario wrong-side-head --trials 3 --seed 5 --conditions ideal --threads 2 --json";
  const Run whole = run(batch, false);
  REQUIRE(whole.status == 0);
  const auto dir = std::filesystem::temp_directory_path() / "reorient_cli_shards";
  std::filesystem::create_directories(dir);
  std::string parts;
  for (int k : {1, 0}) {  // the files in either order
    const Run part = run(batch + " --shard " + std::to_string(k) + "/2", false);
    REQUIRE(part.status == 0);
    const auto file = dir / ("part" + std::to_string(k) + ".json");
    std::ofstream(file) << part.out;
    parts += " '" + file.string() + "'";
  }
  const Run merged = run("merge" + parts, false);
  REQUIRE(merged.status == 0);
  nlohmann::json a = nlohmann::json::parse(whole.out), b = nlohmann::json::parse(merged.out);
  a.erase("wall_s");
  b.erase("wall_s");
  CHECK(a == b);
  CHECK(a.at("trials") == 3);
  CHECK(run(batch + " --shard 2/2").status == 2);
  CHECK(run("trials --scenario wrong-side-head --trials 3 --shard 0/2").status == 2);  // a part is JSON only
  const Run one = run("merge '" + (dir / "part0.json").string() + "'");
  CHECK(one.status == 2);
  CHECK_THAT(one.out, Catch::Contains("parts missing: 1/2"));
}

TEST_CASE("trials and simulate take photographed halls in turn, a bad room image exits 2 with the reason, "
          "parts of the conditions can be turned off",
          "[cli][halls]") {
  const Run batch =
      run("trials --scenario wrong-side-head --trials 3 --room-image examples/rooms --without lens,crowd --json", false);
  REQUIRE(batch.status == 0);
  const auto j = nlohmann::json::parse(batch.out);
  CHECK(j.at("rooms").get<int>() == 3);  // three bundled panoramas, three trials: one each
  for (const auto& r : j.at("per_room")) {
    CHECK(r.at("room").get<std::string>().find(".png") != std::string::npos);
    CHECK(r.at("trials").get<int>() == 1);
  }
  CHECK(j.at("conditions_without") == nlohmann::json::array({"lens", "crowd"}));
  const Run fog = run("trials --scenario wrong-side-head --trials 1 --without lens,fog");
  CHECK(fog.status == 2);
  CHECK_THAT(fog.out, Catch::Contains("--without") && Catch::Contains("fog") && Catch::Contains("field_robots"));
  const Run missing = run("trials --scenario wrong-side-head --trials 1 --room-image examples/rooms/none.png");
  CHECK(missing.status == 2);
  CHECK_THAT(missing.out, Catch::Contains("none.png") && Catch::Contains("no such file"));
  const Run text = run("simulate --scenario wrong-side-head --out /tmp/reorient_cli_halls --room-image README.md");
  CHECK(text.status == 2);
  CHECK_THAT(text.out, Catch::Contains("README.md") && Catch::Contains("cannot be read"));
  const Run help = run("simulate --help");
  CHECK_THAT(help.out, Catch::Contains("--room-image"));
}

TEST_CASE("simulate writes the plots and one history line per frame", "[cli][simulate]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "reorient_cli_simulate_test" / "new_subdir";
  fs::remove_all(dir.parent_path());
  const Run r = run("simulate --scenario wrong-side-head --out '" + dir.string() + "' --seed 3 --frames-at 0,2.5", false);
  REQUIRE(r.status == 0);
  for (const char* name : {"confidence.png", "field_t+0.0s.png", "cylinder_t+0.0s.png", "camera_t+0.0s.png",
                           "field_t+2.5s.png", "cylinder_t+2.5s.png", "camera_t+2.5s.png"}) {
    INFO(name);
    const auto [w, h] = png_size(dir / name);
    CHECK(w > 0);
    CHECK(h > 0);
  }
  std::ifstream csv(dir / "history.csv");
  REQUIRE(csv);
  std::string header, line;
  std::getline(csv, header);
  CHECK(header.rfind("frame,time_s,phase,true_x,true_y,true_theta,est_x,est_y,est_theta,c_0,c_1,", 0) == 0);
  int lines = 0, training = 0;
  bool flip = false;
  while (std::getline(csv, line)) {
    ++lines;
    if (line.find(",training,") != std::string::npos) ++training;
    if (line.find(",flip,") != std::string::npos) flip = true;
  }
  // 30 s of training at 10 Hz, then the trial phase up to 10 s after the flip.
  CHECK(training == 300);
  CHECK(lines > 300);
  CHECK(flip);
  CHECK_THAT(r.out, Catch::Contains("history.csv"));
  fs::remove_all(dir.parent_path());
}

TEST_CASE("simulate rejects bad input with exit 2", "[cli][simulate]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "reorient_cli_simulate_bad";
  const std::string out = " --out '" + dir.string() + "'";
  const Run nope = run("simulate --scenario nope" + out);
  CHECK(nope.status == 2);
  CHECK_THAT(nope.out, Catch::Contains("nope"));
  const Run list = run("simulate --scenario wrong-side-head --frames-at 1,x" + out);
  CHECK(list.status == 2);
  CHECK_THAT(list.out, Catch::Contains("'x'"));
  const Run empty_item = run("simulate --scenario wrong-side-head --frames-at 1,,2" + out);
  CHECK(empty_item.status == 2);
  const Run range = run("simulate --scenario wrong-side-head --frames-at 500" + out);
  CHECK(range.status == 2);
  CHECK_THAT(range.out, Catch::Contains("500"));
  // A regular file where the directory should be: it cannot be created.
  const fs::path file = fs::temp_directory_path() / "reorient_cli_simulate_file";
  std::ofstream(file) << "x";
  const Run blocked = run("simulate --scenario wrong-side-head --out '" + (file / "sub").string() + "'");
  CHECK(blocked.status == 2);
  CHECK_THAT(blocked.out, Catch::Contains("reorient_cli_simulate_file"));
  fs::remove(file);
  const Run missing = run("simulate --scenario wrong-side-head");
  CHECK(missing.status == 2);
  const Run help = run("simulate --help");
  CHECK(help.status == 0);
  CHECK_THAT(help.out, Catch::Contains("--scenario") && Catch::Contains("--out") && Catch::Contains("--seed") &&
                           Catch::Contains("--room-seed") && Catch::Contains("--frames-at"));
  CHECK_FALSE(fs::exists(dir));  // nothing is created when the input is bad
}

TEST_CASE("replay reruns the stream simulate recorded bit for bit and reads other parameters from --config",
          "[cli][replay]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "reorient_cli_replay_test";
  fs::remove_all(dir);
  const Run sim = run("simulate --scenario wrong-side-head --out '" + dir.string() + "' --seed 2 --frames-at 0", false);
  REQUIRE(sim.status == 0);
  CHECK_THAT(sim.out, Catch::Contains("stream.bin") && Catch::Contains("truth.json"));
  {
    // The world's camera offsets of this realistic trial, for a calibration to be checked against.
    std::ifstream f(dir / "truth.json");
    const auto truth = nlohmann::json::parse(f);
    for (const char* key : {"camera_yaw_deg", "camera_pitch_deg", "camera_roll_deg", "neck_height_m"})
      CHECK(truth.at(key).get<double>() != 0);
    CHECK(std::abs(truth.at("camera_pitch_deg").get<double>()) < 15);
  }
  const std::string stream = (dir / "stream.bin").string();
  int history_lines = -1;  // without the header
  {
    std::ifstream csv(dir / "history.csv");
    std::string line;
    while (std::getline(csv, line)) ++history_lines;
  }

  const Run json = run("replay '" + stream + "' --json", false);
  REQUIRE(json.status == 0);
  const auto j = nlohmann::json::parse(json.out);
  CHECK(j.at("bit_identical") == true);
  CHECK(j.at("differing_frames") == 0);
  CHECK(j.at("frames") == history_lines);
  CHECK(j.at("training_frames") == 300);
  REQUIRE(j.at("segments").size() == 2);
  CHECK(j.at("segments")[1].at("phase") == "trial");
  CHECK(j.at("view_error_deg").at("count").get<int>() > 0);
  CHECK(j.at("trial_view_error_deg").at("rms").get<double>() >= j.at("trial_view_error_deg").at("mean").get<double>());
  CHECK(j.at("config").is_null());

  // --csv: one line per frame, its errors those the JSON summarises.
  const fs::path frames_csv = dir / "frames.csv";
  REQUIRE(run("replay '" + stream + "' --csv '" + frames_csv.string() + "'", false).status == 0);
  {
    std::ifstream csv(frames_csv);
    std::string header, line;
    REQUIRE(std::getline(csv, header));
    CHECK(header == "frame,time_s,phase,view_error_deg,wall_error_m,angular_variance_deg2,evidence,confidence_0,"
                    "confidence_1,perceived_tiles");
    int lines = 0, with_error = 0, trial = 0;
    double largest = 0;
    while (std::getline(csv, line)) {
      ++lines;
      std::vector<std::string> fields;
      std::stringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
      if (line.back() == ',') fields.emplace_back();
      REQUIRE(fields.size() == 10);
      trial += fields[2] == "trial";
      if (!fields[3].empty()) {
        ++with_error;
        largest = std::max(largest, std::stod(fields[3]));
      }
      CHECK(std::stod(fields[7]) + std::stod(fields[8]) == Approx(1.0).margin(1e-6));
    }
    CHECK(lines == history_lines);
    CHECK(trial == history_lines - 300);
    CHECK(with_error == j.at("view_error_deg").at("count").get<int>());
    CHECK(largest == Approx(j.at("view_error_deg").at("max").get<double>()).epsilon(1e-6));
  }
  CHECK(run("replay '" + stream + "' --csv '" + (dir / "no" / "such" / "dir.csv").string() + "'").status == 2);
  const Run ideal = run("replay '" + stream + "' --measurement ideal --init true-view --particles 5 --json", false);
  REQUIRE(ideal.status == 0);
  const auto ij = nlohmann::json::parse(ideal.out);
  CHECK(ij.at("measurement") == "ideal");
  CHECK(ij.at("segments")[0].at("particles") == 5);
  const Run perfect = run("replay '" + stream + "' --measurement perfect");
  CHECK(perfect.status == 2);
  CHECK_THAT(perfect.out, Catch::Contains("--measurement") && Catch::Contains("perfect"));
  CHECK(run("replay '" + stream + "' --init somewhere").status == 2);

  const Run human = run("replay '" + stream + "'");
  CHECK(human.status == 0);
  CHECK_THAT(human.out, Catch::Contains("bit-identical: yes") && Catch::Contains("e_mθ trial phase") &&
                            Catch::Contains("300 training"));

  // The recording ran the default configuration (an empty file): the same confidences. thesis.yaml
  // counts particles and keeps α constant (thesis mode): other confidences.
  const fs::path empty = dir / "empty.yaml";
  std::ofstream(empty) << "# the defaults\n";
  const Run defaults = run("replay '" + stream + "' --config '" + empty.string() + "' --json", false);
  REQUIRE(defaults.status == 0);
  CHECK(nlohmann::json::parse(defaults.out).at("bit_identical") == true);
  const Run thesis = run("replay '" + stream + "' --config examples/spl_nao/config/thesis.yaml --json", false);
  REQUIRE(thesis.status == 0);
  CHECK(nlohmann::json::parse(thesis.out).at("bit_identical") == false);
  // Our configuration turns F^R about the twin cameras and adds the contrast evidence: other confidences.
  const Run ours = run("replay '" + stream + "' --config examples/spl_nao/config/ours.yaml --json", false);
  REQUIRE(ours.status == 0);
  const auto t = nlohmann::json::parse(ours.out);
  CHECK(t.at("bit_identical") == false);
  CHECK(t.at("differing_frames").get<int>() > 0);
  CHECK(t.at("config") == "examples/spl_nao/config/ours.yaml");

  // Another cylinder, a missing or damaged stream: exit 2 with the reason.
  const fs::path wide = dir / "wide.yaml";
  std::ofstream(wide) << "room_awareness:\n  cylinder:\n    radius: 4.5\n";
  const Run cylinder = run("replay '" + stream + "' --config '" + wide.string() + "'");
  CHECK(cylinder.status == 2);
  CHECK_THAT(cylinder.out, Catch::Contains("radius") && Catch::Contains("4.5"));
  const Run missing = run("replay '" + (dir / "nope.bin").string() + "'");
  CHECK(missing.status == 2);
  CHECK_THAT(missing.out, Catch::Contains("nope.bin"));
  const fs::path cut = dir / "cut.bin";
  {
    std::ifstream in(stream, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  const Run truncated = run("replay '" + cut.string() + "'");
  CHECK(truncated.status == 2);
  CHECK_THAT(truncated.out, Catch::Contains("cut.bin: byte ") && Catch::Contains("truncated"));
  const Run help = run("replay --help");
  CHECK(help.status == 0);
  CHECK_THAT(help.out, Catch::Contains("STREAM") && Catch::Contains("--config") && Catch::Contains("--json"));
  fs::remove_all(dir);
}

TEST_CASE("calibrate camera estimates the mount from the stream simulate recorded, near the truth it wrote",
          "[cli][calibrate]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "reorient_cli_calibrate_camera";
  fs::remove_all(dir);
  const Run sim = run("simulate --scenario wrong-side-head --out '" + dir.string() + "' --seed 2 --frames-at 0", false);
  REQUIRE(sim.status == 0);
  const std::string stream = (dir / "stream.bin").string();
  const fs::path mount = dir / "mount.yaml";
  const Run cal = run("calibrate camera '" + stream + "' --body-turn --neck-sigma 0.005 --json --out '" +
                          mount.string() + "'",
                      false);
  REQUIRE(cal.status == 0);
  const auto j = nlohmann::json::parse(cal.out);
  std::ifstream f(dir / "truth.json");
  const auto truth = nlohmann::json::parse(f);
  // The training walks and sways: the estimate is within a degree of the truth (docs/calibration.md has
  // the figures); a sign or axis error would miss the pitch offset of this trial by several degrees.
  for (const char* key : {"camera_yaw_deg", "camera_pitch_deg", "camera_roll_deg"}) {
    INFO(key);
    CHECK(std::abs(j.at(key).get<double>() - truth.at(key).get<double>()) < 1.0);
    CHECK(j.at("std").at(key).get<double>() > 0);
  }
  // The walk lets the neck height trade against the pitch (docs/calibration.md): centimetres, not metres.
  CHECK(std::abs(j.at("neck_height_m").get<double>() - truth.at("neck_height_m").get<double>()) < 0.1);
  CHECK(j.at("frames_used").get<int>() >= 20);
  CHECK(j.at("frames_used").get<int>() <= j.at("frames").get<int>());
  CHECK_THAT(j.at("summary").get<std::string>(), Catch::Contains("CONVERGENCE"));
  // The mount section loads as a robot configuration (replay reads --config strictly).
  const Run loaded = run("replay '" + stream + "' --config '" + mount.string() + "' --json", false);
  REQUIRE(loaded.status == 0);
  CHECK(nlohmann::json::parse(loaded.out).at("bit_identical") == true);
  const Run human = run("calibrate camera '" + stream + "'");
  CHECK(human.status == 0);
  CHECK_THAT(human.out, Catch::Contains("camera pitch") && Catch::Contains("frames"));

  // A stream without line pixels (the hexagonal arena has no field lines), a missing file: refused.
  const fs::path arena = dir / "arena";
  const Run hex = run("simulate --scenario hexagon-wrong-twin --out '" + arena.string() + "' --frames-at 0", false);
  REQUIRE(hex.status == 0);
  const Run none = run("calibrate camera '" + (arena / "stream.bin").string() + "'");
  CHECK(none.status == 2);
  CHECK_THAT(none.out, Catch::Contains("no line observations") && Catch::Contains("0 frames"));
  const Run missing = run("calibrate camera '" + (dir / "nope.bin").string() + "'");
  CHECK(missing.status == 2);
  CHECK_THAT(missing.out, Catch::Contains("nope.bin"));
  const Run bad_sigma = run("calibrate camera '" + stream + "' --neck-sigma -1");
  CHECK(bad_sigma.status == 2);
  const Run help = run("calibrate --help");
  CHECK(help.status == 0);
  CHECK_THAT(help.out, Catch::Contains("camera"));
  fs::remove_all(dir);
}

TEST_CASE("calibrate cylinder and calibrate confidences read the streams simulate recorded and write loadable sections",
          "[cli][calibrate]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "reorient_cli_calibrate_views";
  fs::remove_all(dir);
  const fs::path walk = dir / "walk", head = dir / "head";
  REQUIRE(run("simulate --scenario wrong-side-walk --out '" + walk.string() + "' --seed 2 --frames-at 0", false).status == 0);
  REQUIRE(run("simulate --scenario wrong-side-head --out '" + head.string() + "' --seed 3 --frames-at 0", false).status == 0);
  const std::string walk_stream = (walk / "stream.bin").string(), head_stream = (head / "stream.bin").string();

  // The cylinder from the walking training's views: the fitted values in their bounds, before and after
  // on the same tiles, and a configuration that reads back (the command checks it) holding them.
  const fs::path cylinder = dir / "cylinder.yaml";
  const Run cyl = run("calibrate cylinder '" + walk_stream + "' --json --out '" + cylinder.string() + "'", false);
  REQUIRE(cyl.status == 0);
  const auto c = nlohmann::json::parse(cyl.out);
  CHECK(c.at("radius").get<double>() >= 2.5);
  CHECK(c.at("radius").get<double>() <= 12.0);
  CHECK(c.at("z_min").get<double>() < c.at("z_max").get<double>());
  CHECK(c.at("places").get<int>() >= 2);
  CHECK(c.at("frames_used").get<int>() <= c.at("frames").get<int>());
  CHECK(c.at("ssd_before").at("tiles").get<int>() == c.at("ssd_after").at("tiles").get<int>());
  CHECK(c.at("ssd_after").at("tiles").get<int>() > 0);
  CHECK_THAT(c.at("summary").get<std::string>(), Catch::Contains("CONVERGENCE"));
  {
    std::ifstream f(cylinder);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    CHECK_THAT(text, Catch::Contains("room_awareness:\n  cylinder:\n    radius: "));
    CHECK_THAT(text, Catch::Contains("wall_offset: ["));
  }
  const Run cyl_missing = run("calibrate cylinder '" + (dir / "nope.bin").string() + "'");
  CHECK(cyl_missing.status == 2);
  CHECK_THAT(cyl_missing.out, Catch::Contains("nope.bin"));

  // The confidences fitted on one stream, scored on another: the keys the issue names, the section and
  // the reliability diagram written; the section's temperature is the one reported.
  const fs::path conf = dir / "confidence.yaml", plot = dir / "reliability.png";
  const Run cc = run("calibrate confidences --train '" + walk_stream + "' --test '" + head_stream + "' --json --out '" +
                         conf.string() + "' --plot '" + plot.string() + "'",
                     false);
  REQUIRE(cc.status == 0);
  const auto j = nlohmann::json::parse(cc.out);
  for (const char* key : {"ece_before", "ece_after"}) {
    CHECK(j.at(key).get<double>() >= 0.0);
    CHECK(j.at(key).get<double>() <= 1.0);
  }
  for (const char* key : {"brier_before", "brier_after"}) {
    CHECK(j.at(key).get<double>() >= 0.0);
    CHECK(j.at(key).get<double>() <= 2.0);
  }
  CHECK(j.at("train_frames").get<int>() >= 100);
  CHECK(j.at("test_frames").get<int>() > 0);
  CHECK(j.at("temperature").get<double>() > 0.0);
  {
    std::ifstream f(conf);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::string key = "confidence_calibration:\n    temperature: ";
    const std::size_t at = text.find(key);
    REQUIRE(at != std::string::npos);
    CHECK(std::stod(text.substr(at + key.size())) == j.at("temperature").get<double>());
    std::ifstream png(plot, std::ios::binary);
    std::string magic(8, '\0');
    png.read(magic.data(), 8);
    CHECK(magic == std::string("\x89PNG\r\n\x1a\n", 8));
  }
  const Run no_test = run("calibrate confidences --train '" + walk_stream + "' --test '" + (dir / "nope.bin").string() + "'");
  CHECK(no_test.status == 2);
  CHECK_THAT(no_test.out, Catch::Contains("nope.bin"));
  fs::remove_all(dir);
}
