// End-to-end tests of the reorient command-line tool: exit codes, JSON fields, messages.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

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

/// Width and height from a PNG file's IHDR chunk (0, 0 when it is not a PNG), without decoding it.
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
                    "confidence_1,perceived_tiles,position_error_m,heading_error_deg");
    int lines = 0, with_error = 0, trial = 0, training_off = 0;
    double training_position_sq = 0;
    double largest = 0;
    while (std::getline(csv, line)) {
      ++lines;
      std::vector<std::string> fields;
      std::stringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
      if (line.back() == ',') fields.emplace_back();
      REQUIRE(fields.size() == 12);
      trial += fields[2] == "trial";
      const double position = std::stod(fields[10]), heading = std::stod(fields[11]);
      CHECK(position >= 0);
      CHECK(heading >= 0);
      CHECK(heading <= 180.0 + 1e-9);
      if (fields[2] == "training") {
        training_position_sq += position * position;
        training_off += position > 0.15 || heading > 5.0;
      }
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
    // The training localization the JSON summarises is the CSV's training lines'.
    const auto& loc = j.at("training_localization");
    CHECK(loc.at("position_error_m").at("count") == 300);
    CHECK(loc.at("position_error_m").at("rms").get<double>() == Approx(std::sqrt(training_position_sq / 300)).epsilon(1e-6));
    CHECK(loc.at("frames_off") == training_off);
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
  // Started at the nominal mount instead of the initial search's best grid point, the solve on this
  // trial (3.6° pitch offset) settles on a worse association (docs/calibration.md, "Where the solve starts").
  const Run nominal = run("calibrate camera '" + stream + "' --body-turn --neck-sigma 0.005 --no-search --json", false);
  REQUIRE(nominal.status == 0);
  CHECK(j.at("rms_px").get<double>() < nlohmann::json::parse(nominal.out).at("rms_px").get<double>());
  // Each frame's body shifted as well: more freedom per frame, a closer fit.
  const Run shifted =
      run("calibrate camera '" + stream + "' --body-turn --neck-sigma 0.005 --body-shift 0.05 --json", false);
  REQUIRE(shifted.status == 0);
  CHECK(nlohmann::json::parse(shifted.out).at("rms_px").get<double>() < j.at("rms_px").get<double>());
  CHECK(run("calibrate camera '" + stream + "' --body-shift 0").status == 2);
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
  const Run tilt_alone = run("calibrate camera '" + stream + "' --tilt-sigma 0.02");
  CHECK(tilt_alone.status == 2);
  CHECK_THAT(tilt_alone.out, Catch::Contains("--tilt-sigma needs --body-turn"));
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
  // On the elevation band with the band kept: the radius fitted, the recorded band as it was.
  const Run banded = run("calibrate cylinder '" + walk_stream + "' --json --elevation-band 0 0.26 --fixed-band", false);
  REQUIRE(banded.status == 0);
  const auto b = nlohmann::json::parse(banded.out);
  CHECK(b.at("radius").get<double>() >= 2.5);
  CHECK(b.at("z_min").get<double>() == 0.4);
  CHECK(b.at("z_max").get<double>() == 1.6);
  CHECK_FALSE((b.contains("std") && b.at("std").is_object() && b.at("std").contains("z_min")));
  const Run bad_band = run("calibrate cylinder '" + walk_stream + "' --elevation-band 0.3 0.2");
  CHECK(bad_band.status != 0);
  CHECK_THAT(bad_band.out, Catch::Contains("elevation_band"));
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

namespace {

/// A wrong-side head-only scenario short enough for a CLI test: 10 s of training, 3 s of trial, in the
/// ideal world; written into `dir`, its path returned.
std::string short_scenario(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const auto path = dir / "short.yaml";
  std::ofstream(path) << "base: wrong-side-head\nconditions: ideal\ntraining_s: 10\ntimeout_s: 3\n"
                         "observe_after_command_s: 1\n";
  return path.string();
}

/// The cells of a Markdown table row, trimmed ("| a | b |" gives {"a", "b"}).
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream in(row);
  std::string cell;
  std::getline(in, cell, '|');  // before the first bar
  while (std::getline(in, cell, '|')) {
    const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string one_decimal(double v) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << v;
  return o.str();
}

}  // namespace

TEST_CASE("trials --features none runs the reference MCL alone: no feature, no command", "[cli][features]") {
  const auto dir = std::filesystem::temp_directory_path() / "reorient_cli_features_none";
  std::filesystem::remove_all(dir);
  const std::string batch =
      "trials --scenario '" + short_scenario(dir) + "' --trials 2 --seed 3 --features none --json";
  const Run r = run(batch, false);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("features") == nlohmann::json::array());
  CHECK(j.at("localization") == "reference");
  CHECK(j.at("trials") == 2);
  CHECK(j.at("none") == 2);
  CHECK(j.at("flip") == 0);
  CHECK(j.at("purge") == 0);
  CHECK(j.at("flip_time_mean_s").is_null());
  CHECK(j.at("purge_time_mean_s").is_null());
  for (const char* k : {"median", "p90", "max"}) CHECK(j.at("time_to_correct_command_s").at(k).is_null());
  // With the room-awareness the same batch names its feature and the same localization.
  const Run room = run("trials --scenario '" + (dir / "short.yaml").string() + "' --trials 2 --seed 3 --json", false);
  REQUIRE(room.status == 0);
  const auto k = nlohmann::json::parse(room.out);
  CHECK(k.at("features") == nlohmann::json::array({"room"}));
  CHECK(k.at("localization") == "reference");
  // The parts of a batch without features merge into it.
  std::string parts;
  for (int part : {0, 1}) {
    const Run p = run(batch + " --shard " + std::to_string(part) + "/2", false);
    REQUIRE(p.status == 0);
    const auto file = dir / ("part" + std::to_string(part) + ".json");
    std::ofstream(file) << p.out;
    parts += " '" + file.string() + "'";
  }
  const Run merged = run("merge" + parts, false);
  REQUIRE(merged.status == 0);
  nlohmann::json whole = j, back = nlohmann::json::parse(merged.out);
  whole.erase("wall_s");
  back.erase("wall_s");
  CHECK(back == whole);
  const Run both = run("trials --scenario wrong-side-head --trials 1 --features none,room");
  CHECK(both.status == 2);
  CHECK_THAT(both.out, Catch::Contains("--features none cannot be combined"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("trials --set changes one key of the robot configuration and refuses a bad setting", "[cli][settings]") {
  const auto dir = std::filesystem::temp_directory_path() / "reorient_cli_trials_set";
  std::filesystem::remove_all(dir);
  const std::string batch = "trials --scenario '" + short_scenario(dir) + "' --trials 1 --json";
  CHECK(run(batch + " --set room_awareness.filter.motion.alpha=0.24", false).status == 0);
  CHECK(run(batch + " --config examples/spl_nao/config/ours.yaml --set controller.margin=0.2", false).status == 0);
  const Run empty = run(batch + " --set a..b=1");
  CHECK(empty.status == 2);
  CHECK_THAT(empty.out, Catch::Contains("--set") && Catch::Contains("an empty part in the key of 'a..b=1'"));
  const Run unknown = run(batch + " --set room_awareness.filter.particels=3");
  CHECK(unknown.status == 2);
  CHECK_THAT(unknown.out, Catch::Contains("room_awareness.filter.particels: unknown key"));
  const Run invalid = run(batch + " --set room_awareness.filter.motion.alpha=-1");
  CHECK(invalid.status == 2);
  CHECK_THAT(invalid.out, Catch::Contains("alpha must be finite and >= 0"));
  const Run no_value = run(batch + " --set controller.margin");
  CHECK(no_value.status == 2);
  CHECK_THAT(no_value.out, Catch::Contains("expects KEY=VALUE"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("table prints batch files as one Markdown row each, under the name of their directory", "[cli][table]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "reorient_cli_table";
  fs::remove_all(dir);
  const std::string batch = "trials --scenario '" + short_scenario(dir) + "' --trials 2 --seed 11 --json";
  const std::vector<std::pair<std::string, std::string>> systems{
      {"ours", ""}, {"thesis", " --config examples/spl_nao/config/thesis.yaml"}, {"reference", " --features none"}};
  std::vector<nlohmann::json> batches;
  for (const auto& [name, options] : systems) {
    fs::create_directories(dir / name);
    const Run r = run(batch + options, false);
    REQUIRE(r.status == 0);
    std::ofstream(dir / name / "short.json") << r.out;
    batches.push_back(nlohmann::json::parse(r.out));
  }
  const Run t = run("table '" + (dir / "ours").string() + "' '" + (dir / "thesis").string() + "' '" +
                        (dir / "reference" / "short.json").string() + "'",
                    false);
  REQUIRE(t.status == 0);
  const std::vector<std::string> lines = lines_of(t.out);
  REQUIRE(lines.size() == 2 + systems.size());
  const std::vector<std::string> header = cells(lines[0]);
  REQUIRE(header.size() == 13);
  CHECK(header[0] == "scenario");
  CHECK(header[1] == "system");
  CHECK(header[2] == "trials");
  CHECK(lines[1].rfind("|---|", 0) == 0);
  CHECK(cells(lines[1]).size() == 13);
  for (std::size_t i = 0; i < systems.size(); ++i) {
    const nlohmann::json& b = batches[i];
    const std::vector<std::string> row = cells(lines[2 + i]);
    INFO(lines[2 + i]);
    REQUIRE(row.size() == 13);
    CHECK(row[0] == "`" + b.at("scenario").get<std::string>() + "`");
    CHECK(row[1] == systems[i].first);  // the systems in the order given
    CHECK(row[2] == std::to_string(b.at("trials").get<int>()));
    CHECK(row[3] == std::to_string(b.at("rooms").get<int>()));
    const auto share = [&](const char* key) {
      const int k = b.at(key).get<int>();
      return std::to_string(k) + " (" + one_decimal(100.0 * k / b.at("trials").get<int>()) + " %";
    };
    CHECK(row[4].rfind(share("correct"), 0) == 0);
    CHECK(row[5].rfind(share("flip"), 0) == 0);
    if (b.at("flip").get<int>() > 0)
      CHECK_THAT(row[5], Catch::Contains(one_decimal(b.at("flip_time_mean_s").get<double>()) + " s)"));
    CHECK(row[6].rfind(share("purge"), 0) == 0);
    CHECK(row[7].rfind(share("failed"), 0) == 0);
    CHECK(row[8] == std::to_string(b.at("wrong_command").get<int>()));
    CHECK(row[9] == std::to_string(b.at("false_flip").get<int>()));
    CHECK(row[10] == std::to_string(b.at("later_wrong_command").get<int>()));
    const nlohmann::json& right = b.at("time_to_correct_command_s");
    CHECK(row[11] == (right.at("median").is_null()
                          ? std::string("- / - s")
                          : one_decimal(right.at("median").get<double>()) + " / " +
                                one_decimal(right.at("p90").get<double>()) + " s"));
  }
  // The reference MCL never commands: no flip, no purge, and no time to a right command.
  const std::vector<std::string> reference = cells(lines[4]);
  CHECK(reference[5] == "0 (0.0 %)");
  CHECK(reference[6] == "0 (0.0 %)");
  CHECK(reference[11] == "- / - s");
  // --plot: the same table, and the share of correct trials as bars.
  const fs::path png = dir / "correct.png";
  const Run p = run("table '" + (dir / "ours").string() + "' '" + (dir / "thesis").string() + "' --plot '" +
                        png.string() + "'",
                    false);
  REQUIRE(p.status == 0);
  CHECK(lines_of(p.out).size() == 4);
  CHECK(cv::imread(png.string()).size() == cv::Size(1200, 600));
  const Run pivot = run("table '" + (dir / "ours").string() + "' --pivot --plot '" + png.string() + "'", false);
  CHECK(pivot.status == 2);
  fs::remove_all(dir);
}

TEST_CASE("table refuses files that are not batches, naming the file and the key", "[cli][table]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "reorient_cli_table_bad";
  fs::remove_all(dir);
  fs::create_directories(dir / "empty");
  const fs::path partial = dir / "partial.json", words = dir / "words.json", list = dir / "list.json",
                 text = dir / "text.json";
  std::ofstream(partial) << R"({"scenario": "wrong-side-head", "trials": 2, "rooms": 1})";
  std::ofstream(words) << R"({"scenario": "wrong-side-head", "trials": "two", "time_to_correct_command_s": {},)"
                           R"( "final_pose_error_m": {}})";
  std::ofstream(list) << "[1, 2]";
  std::ofstream(text) << "not json";
  const Run missing_key = run("table '" + partial.string() + "'");
  CHECK(missing_key.status == 2);
  CHECK_THAT(missing_key.out, Catch::Contains("partial.json") && Catch::Contains("\"time_to_correct_command_s\""));
  const Run not_whole = run("table '" + words.string() + "'");
  CHECK(not_whole.status == 2);
  CHECK_THAT(not_whole.out, Catch::Contains("words.json") && Catch::Contains("\"trials\""));
  const Run array = run("table '" + list.string() + "'");
  CHECK(array.status == 2);
  CHECK_THAT(array.out, Catch::Contains("list.json: not a JSON object"));
  const Run not_json = run("table '" + text.string() + "'");
  CHECK(not_json.status == 2);
  CHECK_THAT(not_json.out, Catch::Contains("text.json: not JSON"));
  const Run no_files = run("table '" + (dir / "empty").string() + "'");
  CHECK(no_files.status == 2);
  CHECK_THAT(no_files.out, Catch::Contains("empty: no .json files"));
  const Run nothing = run("table '" + (dir / "nope").string() + "'");
  CHECK(nothing.status == 2);
  CHECK_THAT(nothing.out, Catch::Contains("nope: no such file or directory"));
  CHECK(run("table").status == 2);
  fs::remove_all(dir);
}

TEST_CASE("plot draws a column of CSV files as a 1200 x 560 PNG and refuses bad columns, cells and labels",
          "[cli][plot]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "reorient_cli_plot";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path a = dir / "a.csv", b = dir / "b.csv", bad = dir / "bad.csv", ragged = dir / "ragged.csv";
  // An empty cell is a gap in the line.
  std::ofstream(a) << "frame,time_s,phase,view_error_deg\n0,-1.0,training,3.5\n1,-0.5,training,\n"
                      "2,0.0,trial,2.0\n3,0.5,trial,1.0\n";
  std::ofstream(b) << "frame,time_s,phase,view_error_deg\n0,-1.0,training,1.5\n1,0.5,trial,4.0\n";
  std::ofstream(bad) << "frame,time_s,phase,view_error_deg\n0,-1.0,training,2.5\n1,0.5,trial,x\n";
  std::ofstream(ragged) << "frame,time_s,phase,view_error_deg\n0,-1.0,training\n";
  const std::string files = "'" + a.string() + "' '" + b.string() + "'";
  const fs::path png = dir / "e.png";
  const Run ok = run("plot " + files + " --y view_error_deg --out '" + png.string() + "' --label ours --label thesis");
  REQUIRE(ok.status == 0);
  const cv::Mat img = cv::imread(png.string());
  CHECK(img.cols == 1200);
  CHECK(img.rows == 560);
  const fs::path trial = dir / "trial.png";
  REQUIRE(run("plot '" + a.string() + "' --y view_error_deg --phase trial --y-min 0 --y-max 5 --out '" +
              trial.string() + "'")
              .status == 0);
  CHECK(cv::imread(trial.string()).size() == cv::Size(1200, 560));

  const fs::path never = dir / "never.png";
  const std::string out = " --out '" + never.string() + "'";
  const Run column = run("plot " + files + " --y wall_error_m" + out);
  CHECK(column.status == 2);
  CHECK_THAT(column.out, Catch::Contains("a.csv: no column 'wall_error_m'") &&
                             Catch::Contains("(columns: frame, time_s, phase, view_error_deg)"));
  const Run x_column = run("plot " + files + " --y view_error_deg --x seconds" + out);
  CHECK(x_column.status == 2);
  CHECK_THAT(x_column.out, Catch::Contains("no column 'seconds'"));
  const Run number = run("plot '" + a.string() + "' '" + bad.string() + "' --y view_error_deg" + out);
  CHECK(number.status == 2);
  CHECK_THAT(number.out, Catch::Contains("bad.csv:3: column 'view_error_deg' holds 'x', not a number"));
  const Run cut = run("plot '" + ragged.string() + "' --y view_error_deg" + out);
  CHECK(cut.status == 2);
  CHECK_THAT(cut.out, Catch::Contains("ragged.csv:2: 3 cells, the header has 4"));
  const Run labels = run("plot " + files + " --y view_error_deg --label ours" + out);
  CHECK(labels.status == 2);
  CHECK_THAT(labels.out, Catch::Contains("1 --label for 2 files"));
  const Run phase = run("plot " + files + " --y view_error_deg --phase warmup" + out);
  CHECK(phase.status == 2);
  CHECK_THAT(phase.out, Catch::Contains("--phase") && Catch::Contains("warmup"));
  const Run range = run("plot " + files + " --y view_error_deg --y-min 3 --y-max 3" + out);
  CHECK(range.status == 2);
  CHECK_THAT(range.out, Catch::Contains("y range"));
  const Run absent = run("plot '" + (dir / "nope.csv").string() + "' --y view_error_deg" + out);
  CHECK(absent.status == 2);
  CHECK_THAT(absent.out, Catch::Contains("nope.csv: cannot open"));
  CHECK(run("plot " + files + out).status == 2);  // --y is required
  CHECK_FALSE(fs::exists(never));                  // nothing is drawn from bad input
  fs::remove_all(dir);
}

TEST_CASE("replay --set changes the recorded room-awareness parameters, --measurement none runs the motion alone",
          "[cli][replay][settings]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "reorient_cli_replay_set";
  fs::remove_all(dir);
  const std::string scenario = short_scenario(dir);
  REQUIRE(run("simulate --scenario '" + scenario + "' --out '" + (dir / "sim").string() + "' --frames-at 0", false)
              .status == 0);
  const std::string stream = "replay '" + (dir / "sim" / "stream.bin").string() + "'";
  const auto replayed = [&](const std::string& options) {
    const Run r = run(stream + options + " --json", false);
    REQUIRE(r.status == 0);
    return nlohmann::json::parse(r.out);
  };
  const nlohmann::json plain = replayed("");
  CHECK(plain.at("bit_identical") == true);
  CHECK(plain.at("set") == nlohmann::json::array());
  const nlohmann::json other = replayed(" --set room_awareness.filter.motion.alpha=0.24");
  CHECK(other.at("bit_identical") == false);
  CHECK(other.at("differing_frames").get<int>() > 0);
  CHECK(other.at("set") == nlohmann::json::array({"room_awareness.filter.motion.alpha=0.24"}));
  // The recorded value set again: the recorded parameters, the recorded confidences.
  CHECK(replayed(" --set room_awareness.filter.motion.alpha=0.02").at("bit_identical") == true);
  const Run outside = run(stream + " --set filter.motion.alpha=0.1");
  CHECK(outside.status == 2);
  CHECK_THAT(outside.out, Catch::Contains("'filter.motion.alpha=0.1'") &&
                              Catch::Contains("a replay changes the room_awareness section only"));
  const Run invalid = run(stream + " --set room_awareness.filter.motion.alpha=-1");
  CHECK(invalid.status == 2);
  CHECK_THAT(invalid.out, Catch::Contains("alpha must be finite and >= 0"));
  const Run measurement = run(stream + " --measurement nothing");
  CHECK(measurement.status == 2);
  CHECK_THAT(measurement.out, Catch::Contains("recorded, ideal or none"));

  // One particle on the true view point that neither moves nor is measured: the CSV shows no spread, and
  // no error on the first frame of either phase (the start of each segment).
  const fs::path csv = dir / "still.csv";
  const nlohmann::json still =
      replayed(" --measurement none --init true-view --particles 1"
               " --set room_awareness.filter.motion.model=static_noise --set room_awareness.filter.motion.alpha=0"
               " --set room_awareness.filter.motion.alpha_per_radian=0"
               " --set room_awareness.filter.motion.alpha_per_metre=0 --csv '" + csv.string() + "'");
  CHECK(still.at("measurement") == "none");
  CHECK(still.at("view_error_deg").at("count").get<int>() > 0);
  CHECK(still.at("view_error_deg").at("max").get<double>() > 10);  // the head sweeps away from the particle
  std::ifstream in(csv);
  std::string line;
  REQUIRE(std::getline(in, line));
  std::string last_phase;
  int starts = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    REQUIRE(f.size() >= 6);
    CHECK(std::stod(f[5]) == 0.0);  // angular_variance_deg2
    if (f[2] != last_phase) {
      ++starts;
      REQUIRE_FALSE(f[3].empty());
      CHECK(std::abs(std::stod(f[3])) < 1e-6);
    }
    last_phase = f[2];
  }
  CHECK(starts == 2);
  fs::remove_all(dir);
}
