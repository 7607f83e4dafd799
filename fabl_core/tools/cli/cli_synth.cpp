#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/errors.hpp"
#include "fabl_core/synthetic/synthetic_gestures.hpp"

namespace fabl_cli
{

namespace
{

struct SynthArgs
{
  std::string out;
  std::string subjects{"1,2,3,4"};
  int repetitions{10};
  bool idle_class{false};
  std::string session;
  int session_subject{9};
  std::string gestures{"idle,right arm up,idle,left pour,idle,left arm up,random,right pour,idle,right arm down,idle,"
    "right serve,idle,left serve,idle,left arm down,idle"};
};

fabl_core::SyntheticGesture gesture_named(const std::string & name)
{
  for (int g = 0; g <= static_cast<int>(fabl_core::SyntheticGesture::random); ++g) {
    if (name == fabl_core::to_string(static_cast<fabl_core::SyntheticGesture>(g))) {return static_cast<fabl_core::SyntheticGesture>(g);}
  }
  throw fabl_core::ConfigError("--gestures: unknown gesture '" + name + "' (the 8 Baxter actions, idle, random)");
}

void run_synth(const SynthArgs & a)
{
  if (a.out.empty() == a.session.empty()) {throw fabl_core::ConfigError("give exactly one of --out DIR or --session FILE");}
  if (!a.out.empty()) {
    std::filesystem::create_directories(a.out);
    int files = 0;
    for (int s : parse_subject_list(a.subjects, "--subjects")) {
      const auto subject = fabl_core::synthetic_subject(static_cast<std::uint32_t>(s));
      for (int g = 0; g < fabl_core::kSyntheticActions; ++g) {
        for (int e = 1; e <= a.repetitions; ++e) {
          const auto seq = fabl_core::synthesize_gesture(static_cast<fabl_core::SyntheticGesture>(g), subject,
              static_cast<std::uint32_t>(1000 * s + e));
          fabl_core::write_baxter_sequence(seq, fmt::format("{}/s{}_a{}_e{}.txt", a.out, s, g + 1, e));
          ++files;
        }
      }
    }
    if (a.idle_class) {
      // Action 9: idle and random motion, alternately, so that the model learns what is no gesture.
      for (int s : parse_subject_list(a.subjects, "--subjects")) {
        const auto subject = fabl_core::synthetic_subject(static_cast<std::uint32_t>(s));
        for (int e = 1; e <= a.repetitions; ++e) {
          const auto g = e % 2 ? fabl_core::SyntheticGesture::idle : fabl_core::SyntheticGesture::random;
          fabl_core::write_baxter_sequence(fabl_core::synthesize_gesture(g, subject, static_cast<std::uint32_t>(2000 * s + e)),
            fmt::format("{}/s{}_a{}_e{}.txt", a.out, s, fabl_core::kBaxterIdleAction, e));
          ++files;
        }
      }
    }
    progress(fmt::format("wrote {} recordings to {}", files, a.out));
    return;
  }
  // A scripted session: the gestures one after another; the schedule (frames) goes to stdout as JSON.
  const auto subject = fabl_core::synthetic_subject(static_cast<std::uint32_t>(a.session_subject));
  fabl_core::SkeletonSequence session;
  nlohmann::json schedule = nlohmann::json::array();
  std::stringstream list(a.gestures);
  int k = 0;
  for (std::string name; std::getline(list, name, ','); ++k) {
    const auto g = gesture_named(name);
    const auto seq = fabl_core::synthesize_gesture(g, subject, static_cast<std::uint32_t>(50000 + k));
    const int start = session.frames();
    fabl_core::append_sequence(session, seq);
    schedule.push_back({{"gesture", name}, {"start_frame", start}, {"end_frame", session.frames() - 1}});
  }
  fabl_core::write_baxter_sequence(session, a.session);
  std::cout << schedule.dump() << std::endl;
}

}  // namespace

void add_synth_command(CLI::App & app)
{
  auto args = std::make_shared<SynthArgs>();
  auto * cmd = app.add_subcommand("synth",
      "Generate synthetic recordings (OpenNI 15 joints, Baxter format) of the 8 serving-drinks gestures");
  cmd->add_option("--out", args->out, "Write a data set s{S}_a{A}_e{E}.txt to this folder");
  cmd->add_option("--subjects", args->subjects, "Subjects of the data set (each a different synthetic person)")->capture_default_str();
  cmd->add_option("--repetitions", args->repetitions, "Repetitions of each gesture per subject")->capture_default_str();
  cmd->add_flag("--idle-class", args->idle_class,
    "Also write idle and random motion as action 9 (class 'idle'), so that the model knows what is no gesture");
  cmd->add_option("--session", args->session, "Write one scripted session to this file; its schedule is printed as JSON");
  cmd->add_option("--session-subject", args->session_subject, "The synthetic person of the session")->capture_default_str();
  cmd->add_option("--gestures", args->gestures, "The session's gestures in order, comma-separated")->capture_default_str();
  cmd->callback([args]() {run_synth(*args);});
}

}  // namespace fabl_cli
