// The firmware image for QEMU's mps2-an500: plans the embedded scenario
// (generated from config/ at build time) once, prints the result as
// `handplan plan --json` does between two marker lines, then the figures
// (SysTick ticks, instructions, stack), and exits with the CLI's exit code.
#include <new>

#include "board.hpp"
#include "decimal.hpp"
#include "embedded_scenario.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "plan_json.hpp"
#include "semihosting.hpp"

#ifndef HANDPLAN_IMAGE_NODES
#define HANDPLAN_IMAGE_NODES 1024
#endif
#ifndef HANDPLAN_IMAGE_EDGES
#define HANDPLAN_IMAGE_EDGES 8192
#endif

namespace {

namespace board = handplan::board;

// The roadmap capacities of the image (docs/CROSS.md): a quarter of the host's,
// still six times what scenario 1 needs.
constexpr int kImageNodes = HANDPLAN_IMAGE_NODES;
constexpr int kImageEdges = HANDPLAN_IMAGE_EDGES;
using Planner = handplan::PmdPlanner<kImageNodes, kImageEdges>;

// Constructed in place at run time, never destroyed: no static constructors
// or destructors to order, and nothing registered with atexit.
template <class T>
struct InPlace {
  alignas(T) unsigned char bytes[sizeof(T)];
  T& make() noexcept { return *new (bytes) T(); }
};
InPlace<handplan::RobotModel> g_robot;
InPlace<handplan::Scene> g_scene;
InPlace<Planner> g_planner;
InPlace<handplan::PlanRequest> g_request;
InPlace<handplan::PlanResult> g_result;

void write_to_console(const char* text, void*) { board::semihost_write0(text); }

// One console line "handplan-firmware: <parts...>".
template <class... Parts>
void say(const Parts*... parts) {
  board::semihost_write0("handplan-firmware: ");
  (board::semihost_write0(parts), ...);
  board::semihost_write0("\n");
}

struct Number {
  char text[board::kDecimalBufferSize];
  explicit Number(long long v) noexcept { board::format_int(v, text); }
  explicit Number(double v) noexcept { board::format_double(v, text); }
};

// 2 instructions per iteration (subs, bne): a known instruction count to
// check the SysTick rate against.
void spin(std::uint32_t iterations) noexcept {
  asm volatile(
      "1:\n\t"
      "subs %0, %0, #1\n\t"
      "bne 1b"
      : "+r"(iterations)
      :
      : "cc");
}

int exit_code(handplan::Status st) {
  if (st == handplan::Status::Ok) return 0;
  if (st == handplan::Status::CapacityExhausted) return 3;
  if (handplan::is_error(st)) return 2;
  return 1;
}

}  // namespace

extern "C" int handplan_firmware_main() {
  board::systick_start();
  say("mps2-an500 (Cortex-M7), scenario ", handplan::embedded::kScenario.name, ", robot ",
      handplan::embedded::kScenario.robot);
  say("roadmap capacities: ", Number(static_cast<long long>(kImageNodes)).text, " nodes, ",
      Number(static_cast<long long>(kImageEdges)).text);

  // The SysTick rate in instructions (icount: 1 instruction = 1 ns, SysTick = 25 MHz).
  constexpr std::uint32_t kSpin = 5000000;
  const std::uint64_t c0 = board::systick_ticks();
  spin(kSpin);
  const std::uint64_t c1 = board::systick_ticks();
  const double per_tick = 2.0 * kSpin / static_cast<double>(c1 - c0);
  say("calibration: ", Number(2.0 * kSpin).text, " instructions in ",
      Number(static_cast<long long>(c1 - c0)).text, " SysTick ticks");

  handplan::RobotModel& robot = g_robot.make();
  handplan::Scene& scene = g_scene.make();
  handplan::PlanRequest& request = g_request.make();
  handplan::PlanResult& result = g_result.make();
  handplan::embedded::fill_robot(robot);
  handplan::embedded::fill_scene(scene);
  handplan::embedded::fill_request(request);
  Planner& planner = g_planner.make();

  const handplan::Status init = planner.init(&robot, &scene);
  if (init != handplan::Status::Ok) {
    say("planner init failed: ", handplan::status_name(init));
    return exit_code(init);
  }
  const std::uint64_t t0 = board::systick_ticks();
  planner.plan(request, result);
  const std::uint64_t t1 = board::systick_ticks();
  const std::uint64_t ticks = t1 - t0;
  const std::size_t stack_peak = board::stack_peak_use();

  // Instructions of the plan: ticks x 40 (one tick = 40 ns of virtual time =
  // 40 instructions), to within one tick.
  const double instructions = static_cast<double>(ticks) * (static_cast<double>(1000000000u) / board::kSysclkHz);
  board::PlanJsonMeta meta;
  meta.mode = request.params.mode == handplan::EdgeMode::Paper ? "paper" : "lazy";
  meta.seed = request.params.seed;
  meta.time_us = instructions / 1000.0;  // virtual time under -icount shift=0

  board::semihost_write0("----- BEGIN handplan-result -----\n");
  {
    board::JsonWriter w(board::TextSink{write_to_console, nullptr});
    w.begin_object();
    board::write_plan_members(w, handplan::embedded::kScenario, planner.checker().world(), result, meta);
    w.key("firmware");
    w.begin_object();
    w.key("board");
    w.value("mps2-an500");
    w.key("cpu");
    w.value("cortex-m7");
    w.key("roadmap_node_capacity");
    w.value(kImageNodes);
    w.key("roadmap_edge_capacity");
    w.value(kImageEdges);
    w.key("systick_ticks");
    w.value(static_cast<long long>(ticks));
    w.key("instructions");
    w.value(instructions);
    w.key("instructions_per_tick_measured");
    w.value(per_tick);
    w.key("stack_peak_bytes");
    w.value(static_cast<long long>(stack_peak));
    w.key("stack_size_bytes");
    w.value(static_cast<long long>(board::stack_size()));
    w.end_object();
    w.end_object();
    w.newline();
  }
  board::semihost_write0("----- END handplan-result -----\n");

  say("plan: ", handplan::status_name(result.status), " in SysTick ticks: ", Number(static_cast<long long>(ticks)).text);
  say("plan: instructions ", Number(instructions).text, ", at 600 MHz (1 instruction per cycle) ms ",
      Number(instructions / 600e6 * 1e3).text);
  say("stack: peak ", Number(static_cast<long long>(stack_peak)).text, " of ",
      Number(static_cast<long long>(board::stack_size())).text);
  if (board::stack_exhausted()) {
    say("stack: the lowest word was overwritten, the stack may have overflowed");
    return 4;
  }
  return exit_code(result.status);
}
