// The launcher's pure layer (deploy/launcher/unit_file.hpp, launch_plan.hpp): unit-file syntax
// and directives, time spans, ExecStart= expansion, role files, After= ordering, and the
// shipped deploy/ tree as golden input (the sim role's order: simulators before drivers before
// ik_svc before the gateway).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "deploy/launcher/launch_plan.hpp"
#include "deploy/launcher/unit_file.hpp"

namespace {

using namespace egomi::launch;

const char* kGolden = R"(# a comment
; another comment
[Unit]
Description=golden %i
After=network-online.target egomi_a.service
After=egomi_b@%i.service
StartLimitIntervalSec=1min
StartLimitBurst=7

[Service]
Type=notify
NotifyAccess=main
WatchdogSec=3s
Restart=on-failure
RestartSec=250ms
RestartPreventExitStatus=2 3
TimeoutStartSec=30s
TimeoutStopSec=1min 30s
User=egomi
Environment=EGOMI_CONFIG=/etc/egomi/x.yaml
Environment=OTHER=1
ExecStartPre=-/usr/bin/fastdds shm clean
ExecStart=@BINDIR@/egomi_x --config ${EGOMI_CONFIG} \
  --section x_%i
ProtectSystem=strict

[Install]
WantedBy=egomi.target
)";

// The message of the UnitFileError `f` throws ("" when it does not throw).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const UnitFileError& e) {
    return e.what();
  }
  return "";
}

TEST(UnitFile, GoldenDirectives) {
  const auto u = parse_unit_file(kGolden, "golden@.service");
  EXPECT_EQ(u.type, StartType::kNotify);
  EXPECT_EQ(u.after, (std::vector<std::string>{"network-online.target", "egomi_a.service", "egomi_b@%i.service"}));
  EXPECT_DOUBLE_EQ(u.watchdog_s, 3.0);
  EXPECT_EQ(u.restart, RestartPolicy::kOnFailure);
  EXPECT_DOUBLE_EQ(u.restart_s, 0.25);
  EXPECT_EQ(u.restart_prevent_exit_status, (std::vector<int>{2, 3}));
  EXPECT_DOUBLE_EQ(u.timeout_start_s, 30.0);
  EXPECT_DOUBLE_EQ(u.timeout_stop_s, 90.0);
  EXPECT_DOUBLE_EQ(u.start_limit_interval_s, 60.0);
  EXPECT_EQ(u.start_limit_burst, 7);
  ASSERT_TRUE(u.egomi_config);
  EXPECT_EQ(*u.egomi_config, "/etc/egomi/x.yaml");
  EXPECT_EQ(u.exec_start_line, 23);
  const auto argv = resolve_command(u, {"left", "/opt/egomi/bin", std::nullopt});
  EXPECT_EQ(argv, (std::vector<std::string>{"/opt/egomi/bin/egomi_x", "--config", "/etc/egomi/x.yaml", "--section",
                                            "x_left"}));
  const auto overridden = resolve_command(u, {"right", "/b", std::string("/tmp/sim.yaml")});
  EXPECT_EQ(overridden[2], "/tmp/sim.yaml");
  EXPECT_EQ(overridden[4], "x_right");
}

TEST(UnitFile, DefaultsAreSystemds) {
  const auto u = parse_unit_file("[Service]\nExecStart=/bin/true\n", "d.service");
  EXPECT_EQ(u.type, StartType::kSimple);
  EXPECT_EQ(u.restart, RestartPolicy::kNo);
  EXPECT_DOUBLE_EQ(u.restart_s, 0.1);
  EXPECT_DOUBLE_EQ(u.timeout_start_s, 90.0);
  EXPECT_DOUBLE_EQ(u.watchdog_s, 0.0);
  EXPECT_FALSE(u.egomi_config);
}

TEST(UnitFile, BadLinesNameFileAndLine) {
  EXPECT_EQ(error_of([] { parse_unit_file("[Service]\nExecStart=/bin/true\nthis is not a key\n", "bad.service"); }),
            "bad.service:3: expected KEY=VALUE or [Section], found 'this is not a key'");
  EXPECT_EQ(error_of([] { parse_unit_file("ExecStart=/bin/true\n", "b.service"); }),
            "b.service:1: 'ExecStart=' before any [Section]");
  EXPECT_EQ(error_of([] { parse_unit_file("[Service\nExecStart=/bin/true\n", "b.service"); }),
            "b.service:1: malformed section header '[Service'");
  EXPECT_EQ(error_of([] { parse_unit_file("[Service]\nExecStart=/bin/true\nWatchdogSec=3 parsecs\n", "b.service"); }),
            "b.service:3: WatchdogSec=: expected a time span such as 3s, 500ms or 1min, found '3 parsecs'");
  EXPECT_EQ(error_of([] { parse_unit_file("[Service]\nType=forking\nExecStart=/bin/true\n", "b.service"); }),
            "b.service:2: Type=: the launcher supports notify, exec and simple, found 'forking'");
  EXPECT_EQ(error_of([] { parse_unit_file("[Service]\nExecStart=/bin/true\nRestart=sometimes\n", "b.service"); }),
            "b.service:3: Restart=: the launcher supports no, on-failure and always, found 'sometimes'");
  EXPECT_EQ(error_of([] { parse_unit_file("[Service]\nExecStart=/bin/true\nRestartPreventExitStatus=2 x\n", "b.service"); }),
            "b.service:3: RestartPreventExitStatus=: expected an integer in [0, 255], found 'x'");
  EXPECT_EQ(error_of([] { parse_unit_file("[Service]\nType=notify\n", "b.service"); }),
            "b.service: no ExecStart= in [Service]");
  EXPECT_EQ(error_of([] { parse_unit_file("[Service]\nExecStart=/a\nExecStart=/b\n", "b.service"); }),
            "b.service:3: a second ExecStart= (only Type=oneshot may have several)");
}

TEST(UnitFile, ExecStartSyntaxTheLauncherDoesNotSupport) {
  auto resolve = [](const std::string& exec) {
    return error_of([&] {
      resolve_command(parse_unit_file("[Service]\nExecStart=" + exec + "\n", "e.service"), {"", "/bin", std::nullopt});
    });
  };
  EXPECT_EQ(resolve("-/bin/true"), "e.service:2: ExecStart=: prefix '-' is not supported by the launcher");
  EXPECT_EQ(resolve("/bin/echo \"a b\""),
            "e.service:2: ExecStart=: quoting is not supported by the launcher (plain words only): '\"a'");
  EXPECT_EQ(resolve("/bin/echo %n"), "e.service:2: ExecStart=: specifier %n is not supported by the launcher");
  EXPECT_EQ(resolve("/bin/echo $HOME"),
            "e.service:2: ExecStart=: only ${EGOMI_CONFIG} may be expanded by the launcher, found '$HOME'");
  EXPECT_EQ(resolve("/x --config ${EGOMI_CONFIG}"),
            "e.service:2: ExecStart= uses ${EGOMI_CONFIG} but the unit sets no Environment=EGOMI_CONFIG= (give "
            "--config FILE)");
  EXPECT_EQ(resolve("/bin/echo 100%%"), "");
}

TEST(TimeSpan, SystemdForms) {
  EXPECT_DOUBLE_EQ(*parse_time_span_s("3s"), 3.0);
  EXPECT_DOUBLE_EQ(*parse_time_span_s("3"), 3.0);
  EXPECT_DOUBLE_EQ(*parse_time_span_s("500ms"), 0.5);
  EXPECT_DOUBLE_EQ(*parse_time_span_s("1min 30s"), 90.0);
  EXPECT_DOUBLE_EQ(*parse_time_span_s("2h"), 7200.0);
  EXPECT_DOUBLE_EQ(*parse_time_span_s("1.5s"), 1.5);
  EXPECT_DOUBLE_EQ(*parse_time_span_s("infinity"), 0.0);
  EXPECT_FALSE(parse_time_span_s(""));
  EXPECT_FALSE(parse_time_span_s("s"));
  EXPECT_FALSE(parse_time_span_s("3 fortnights"));
}

TEST(Role, ParsesAndRejects) {
  EXPECT_EQ(parse_role("# c\n\negomi_a.service  # why\n egomi_b@left.service\n", "r.role"),
            (std::vector<std::string>{"egomi_a.service", "egomi_b@left.service"}));
  EXPECT_EQ(error_of([] { parse_role("egomi_a.service egomi_b.service\n", "r.role"); }),
            "r.role:1: one unit per line, found 'egomi_a.service egomi_b.service'");
  EXPECT_EQ(error_of([] { parse_role("egomi_a\n", "r.role"); }), "r.role:1: expected a unit name NAME.service, found 'egomi_a'");
  EXPECT_EQ(error_of([] { parse_role("a.service\na.service\n", "r.role"); }), "r.role:2: a.service is listed twice");
  EXPECT_EQ(error_of([] { parse_role("# nothing\n", "r.role"); }), "r.role: the role lists no units");
  EXPECT_EQ(unit_file_name("egomi_x@left.service"), "egomi_x@.service");
  EXPECT_EQ(unit_file_name("egomi_x.service"), "egomi_x.service");
  EXPECT_EQ(unit_instance("egomi_x@arm_left.service"), "arm_left");
  EXPECT_EQ(short_name("egomi_x@arm_left.service"), "x@arm_left");
}

TEST(StartOrder, AfterFirstOtherwiseAsListed) {
  // c after b, b after a, d free: a, b, c keep their dependency order; d stays in front of them.
  EXPECT_EQ(start_order({"c", "d", "b", "a"}, {{2}, {}, {3}, {}}), (std::vector<std::size_t>{1, 3, 2, 0}));
  EXPECT_EQ(error_of([] { start_order({"a", "b", "c"}, {{1}, {0}, {}}); }), "After= ordering cycle between a, b");
}

TEST(LaunchPlan, ShippedSimRole) {
  const auto plan = load_launch_plan({EGOMI_SOURCE_DIR "/deploy", "sim", "/opt/egomi/bin", std::string("/s.yaml")});
  EXPECT_EQ(plan.role, "sim");
  ASSERT_EQ(plan.units.size(), 17u);
  auto pos = [&](const std::string& unit) {
    for (std::size_t i = 0; i < plan.units.size(); ++i) {
      if (plan.units[i].unit == unit) return static_cast<int>(i);
    }
    ADD_FAILURE() << unit << " not in the sim role";
    return -1;
  };
  for (const char* sim : {"egomi_motor_sim@torso.service", "egomi_motor_sim@arm_left.service",
                          "egomi_motor_sim@arm_right.service"}) {
    EXPECT_LT(pos(sim), pos("egomi_arm_driver.service")) << sim;
  }
  EXPECT_LT(pos("egomi_motor_sim@neck.service"), pos("egomi_neck_driver.service"));
  EXPECT_LT(pos("egomi_gripper_sim@left.service"), pos("egomi_gripper_driver@left.service"));
  EXPECT_LT(pos("egomi_gripper_sim@right.service"), pos("egomi_gripper_driver@right.service"));
  for (const char* driver : {"egomi_arm_driver.service", "egomi_neck_driver.service",
                             "egomi_gripper_driver@left.service", "egomi_gripper_driver@right.service"}) {
    EXPECT_LT(pos(driver), pos("egomi_ik_svc.service")) << driver;
  }
  EXPECT_LT(pos("egomi_ik_svc.service"), pos("egomi_policy_gateway.service"));
  EXPECT_LT(pos("egomi_replay_server.service"), pos("egomi_policy_gateway.service"));
  const auto& gripper = plan.units[static_cast<std::size_t>(pos("egomi_gripper_driver@left.service"))];
  EXPECT_EQ(gripper.name, "gripper_driver@left");
  EXPECT_EQ(gripper.argv, (std::vector<std::string>{"/opt/egomi/bin/egomi_gripper_driver", "--config", "/s.yaml",
                                                    "--section", "gripper_left"}));
  const auto& replay = plan.units[static_cast<std::size_t>(pos("egomi_replay_server.service"))];
  EXPECT_EQ(replay.file.type, StartType::kExec);
  EXPECT_DOUBLE_EQ(replay.file.watchdog_s, 0.0);
  const auto& sim = plan.units[static_cast<std::size_t>(pos("egomi_motor_sim@neck.service"))];
  EXPECT_EQ(sim.argv.back(), "motor_sim_neck");
  EXPECT_DOUBLE_EQ(sim.file.watchdog_s, 3.0);
}

TEST(LaunchPlan, EveryShippedRoleLoadsWithItsOwnConfigs) {
  for (const char* role : {"robot", "gpu", "rig", "sim", "demo"}) {
    const auto plan = load_launch_plan({EGOMI_SOURCE_DIR "/deploy", role, "/b", std::nullopt});
    EXPECT_FALSE(plan.units.empty()) << role;
  }
  EXPECT_NE(error_of([] { load_launch_plan({EGOMI_SOURCE_DIR "/deploy", "nope", "/b", std::nullopt}); })
                .find("unknown role 'nope': no " EGOMI_SOURCE_DIR "/deploy/roles/nope.role (roles: "),
            std::string::npos);
}

}  // namespace
