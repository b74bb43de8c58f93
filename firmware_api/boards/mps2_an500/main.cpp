// The firmware image for QEMU's mps2-an500: plans the embedded scenario
// (generated from config/ at build time) once through the C firmware API, in
// bounded plan steps, prints the result as `handplan plan --json` does between
// two marker lines, then the figures (SysTick ticks, instructions, stack), and
// exits with the CLI's exit code (0 solved, 1 no path, 2 any other error
// status, faults included, 3 a capacity exhausted; 4 a blown stack).
#include "board.hpp"
#include "decimal.hpp"
#include "embedded_scenario.hpp"
#include "handplan/handplan_firmware.h"
#include "image_app.hpp"
#include "semihosting.hpp"

#ifndef HANDPLAN_IMAGE_STEP_BUDGET
#define HANDPLAN_IMAGE_STEP_BUDGET 10
#endif

namespace {

namespace board = handplan::board;

// Collision checks per plan_step: what a 1 kHz controller might grant per cycle
// (10: the longest step stays under 0.5 M instructions, below 1 ms at 600 MHz).
constexpr long long kStepBudget = HANDPLAN_IMAGE_STEP_BUDGET;
// Ticks the execution may take (60 s at 1 kHz) before the image gives up.
constexpr int kMaxExecuteCycles = 60000;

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

// SysTick ticks -> instructions under -icount shift=0 (1 instruction = 1 ns,
// 1 tick = 1/25 MHz = 40 ns).
double instructions_of(std::uint64_t ticks) {
  return static_cast<double>(ticks) * (1e9 / board::kSysclkHz);
}

int exit_code(handplan_status st) {
  if (st == HANDPLAN_OK) return 0;
  if (st == HANDPLAN_ERR_CAPACITY_EXHAUSTED) return 3;
  if (static_cast<int>(st) < 0) return 2;
  return 1;
}

}  // namespace

extern "C" int handplan_firmware_main() {
  board::systick_start();
  const handplan::embedded::ScenarioInfo& scenario = handplan::embedded::kScenario;
  say("mps2-an500 (Cortex-M7), handplan ", handplan_version(), ", scenario ", scenario.name, ", robot ",
      scenario.robot);

  // The SysTick rate in instructions.
  constexpr std::uint32_t kSpin = 5000000;
  const std::uint64_t c0 = board::systick_ticks();
  spin(kSpin);
  const std::uint64_t c1 = board::systick_ticks();
  const double per_tick = 2.0 * kSpin / static_cast<double>(c1 - c0);
  say("calibration: ", Number(2LL * kSpin).text, " instructions took ", Number(static_cast<long long>(c1 - c0)).text,
      " SysTick ticks");

  const board::ImageRun run = board::plan_embedded(kStepBudget, board::systick_ticks);
  if (run.failed_call != nullptr) {
    say("failed: ", run.failed_call, " returned ", handplan_status_name(run.status));
    return exit_code(run.status);
  }
  // The solved path executed on the devices at 1 kHz: the controller's
  // cyclic calls, timed like the plan steps.
  board::ExecuteRun exec;
  if (run.status == HANDPLAN_OK) exec = board::execute_embedded(kMaxExecuteCycles, board::systick_ticks);
  const std::size_t stack_peak = board::stack_peak_use();
  if (!run.params_match) say("warning: the scenario's planner block sets parameters the C API cannot pass");

  const double instructions = instructions_of(run.plan_ticks);
  const double step_instructions = instructions_of(run.max_step_ticks);
  const double init_instructions = instructions_of(run.init_ticks);
  const double set_scene_instructions = instructions_of(run.set_scene_ticks);
  board::semihost_write0("----- BEGIN handplan-result -----\n");
  {
    board::JsonWriter w(board::TextSink{write_to_console, nullptr});
    w.begin_object();
    // time_us: virtual time of the plan under -icount shift=0 (1 ns per instruction).
    board::write_image_result(w, run, instructions / 1000.0);
    w.key("firmware");
    w.begin_object();
    w.key("board");
    w.value("mps2-an500");
    w.key("cpu");
    w.value("cortex-m7");
    w.key("api");
    w.value("handplan_firmware.h");
    w.key("plan_step_budget_checks");
    w.value(kStepBudget);
    w.key("plan_steps");
    w.value(run.steps);
    w.key("systick_ticks");
    w.value(static_cast<unsigned long long>(run.plan_ticks));
    w.key("instructions");
    w.value(instructions);
    w.key("max_step_instructions");
    w.value(step_instructions);
    w.key("init_instructions");
    w.value(init_instructions);
    w.key("set_scene_instructions");
    w.value(set_scene_instructions);
    w.key("instructions_per_tick_measured");
    w.value(per_tick);
    w.key("execute_instructions");
    w.value(instructions_of(exec.execute_ticks));
    w.key("execute_ticks_called");
    w.value(exec.cycles);
    w.key("max_tick_instructions");
    w.value(instructions_of(exec.max_tick_ticks));
    w.key("tick_instructions");
    w.value(instructions_of(exec.tick_ticks));
    w.key("execute_goal_reached");
    w.value(exec.goal_reached);
    w.key("stack_peak_bytes");
    w.value(static_cast<unsigned long long>(stack_peak));
    w.key("stack_size_bytes");
    w.value(static_cast<unsigned long long>(board::stack_size()));
    w.end_object();
    w.end_object();
    w.newline();
  }
  board::semihost_write0("----- END handplan-result -----\n");

  say("plan: ", handplan_status_name(run.status), " after ", Number(static_cast<long long>(run.steps)).text,
      " plan steps of ", Number(kStepBudget).text, " checks, ", Number(static_cast<long long>(run.plan_ticks)).text,
      " SysTick ticks");
  say("plan: ", Number(instructions).text, " instructions, ", Number(instructions / 600e3).text,
      " ms at 600 MHz and 1 instruction per cycle; longest step ", Number(step_instructions).text,
      " instructions (", Number(step_instructions / 600.0).text, " us at 600 MHz)");
  say("init: ", Number(init_instructions).text, " instructions (handplan_init); set_scene: ",
      Number(set_scene_instructions).text, " instructions");
  if (run.status == HANDPLAN_OK) {
    const double max_tick = instructions_of(exec.max_tick_ticks);
    say("execute: ", Number(instructions_of(exec.execute_ticks)).text, " instructions (handplan_execute); ",
        Number(static_cast<long long>(exec.cycles)).text, " ticks for a trajectory of ",
        Number(exec.trajectory_duration).text, " s, the last one ", handplan_status_name(exec.status),
        exec.goal_reached ? ", at the goal" : ", NOT at the goal", exec.contact ? ", with contact" : ", no contact");
    say("execute: longest tick ", Number(max_tick).text, " instructions (", Number(max_tick / 600.0).text,
        " us at 600 MHz); mean ",
        Number(exec.cycles > 0 ? instructions_of(exec.tick_ticks) / exec.cycles : 0.0).text, " instructions");
  }
  say("stack: peak ", Number(static_cast<long long>(stack_peak)).text, " of ",
      Number(static_cast<long long>(board::stack_size())).text, " bytes");
  board::finish_embedded();
  if (board::stack_exhausted()) {
    say("stack: the lowest word was overwritten, the stack may have overflowed");
    return 4;
  }
  if (run.status == HANDPLAN_OK && (!exec.goal_reached || exec.contact)) {
    say("execute: the path's execution did not end at rest at the goal without contact");
    return 5;
  }
  return exit_code(run.status);
}
