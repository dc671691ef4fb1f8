// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target for the MELFA reply decoder and answer parsers. Built two ways:
//  - by scripts/fuzz_melfa.sh with clang -fsanitize=fuzzer,address,undefined (libFuzzer drives
//    LLVMFuzzerTestOneInput; -DPHENOARM_LIBFUZZER leaves out main);
//  - as the bench-melfa-decoder-fuzz executable with any compiler: a bounded, seeded
//    mutation loop over the same entry point, printing how many inputs it ran.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "devices/arm/melfa_codec.h"

namespace {

using namespace phenoarm::devices;

// Invariants that must hold for any input; a violation aborts (a crash for libFuzzer).
void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "invariant violated: %s\n", what);
    std::abort();
  }
}

void exercise(std::string_view text) {
  auto reply = decodeMelfaReply(text);
  if (reply) {
    // The answer is what follows the 3-character prefix.
    check(text.size() >= 3 + reply->answer.size(), "answer longer than the reply");
    check(reply->ok || reply->error_number >= 0, "negative error number");
  } else {
    check(!reply.error().message.empty(), "error without a message");
  }
  const std::string_view answer = reply ? std::string_view(reply->answer) : text;
  (void)parsePposfAnswer(answer);
  (void)parseJposfAnswer(answer);
  (void)parseStateAnswer(answer);
  (void)parseErrorAnswer(answer);
  (void)parseOpenAnswer(answer);
  (void)parseOverrideAnswer(answer);
  (void)parseHandStatusAnswer(answer);
  if (auto p = parsePositionLiteral(answer)) {
    // A parsed literal formats and parses back to the same flags.
    auto again = parsePositionLiteral(formatPositionLiteral(*p));
    check(again.ok(), "formatted literal does not parse");
    check(again->fl1 == p->fl1 && again->fl2 == p->fl2, "flags changed in a round trip");
  }
  (void)parseJointLiteral(answer);
  (void)decodeMelfaRequest(text);
}

const std::vector<std::string>& seeds() {
  static const std::vector<std::string> kSeeds = {
      "QoK\r",
      "Qok4140;2",
      "QeR5640",
      "Qer2602;14",
      "QoKX;290.62;Y;-0.09;Z;11.26;A;-179.94;B;-0.26;C;179.93;L1;0.00;;6,0;100;0.00;00000000",
      "QoKJ1;10.00;J2;-20.50;J3;90.00;J4;0.00;J5;45.25;J6;-180.00;****,****;30;12.5;00000000",
      "Qok2.MB5;100;100;5;A1124220;1;1;;;;;;;;;REP;START;1;0",
      "QoK3F;3F;7,0;3,5,A,1E,32,46,64;MB5;PRM;RV-4A;CRn-5xx;MELFA;03-11-19;Ver.J4;ENG;C;1;1;8;",
      "QoK900;2;1;902;1;1;-1;-1;-1",
      "(400.00,-12.35,600.00,180.00,0.00,-90.50)(6,1048576)",
      "1;9;EXECMOV P1\r",
  };
  return kSeeds;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  exercise(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}

#ifndef PHENOARM_LIBFUZZER
// Without libFuzzer: mutate the seeds (flip, insert, delete, truncate, splice) for a bounded
// number of inputs. Usage: bench-melfa-decoder-fuzz [inputs=200000] [seed=1].
int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 200000;
  std::mt19937 rng(argc > 2 ? static_cast<unsigned>(std::atol(argv[2])) : 1u);
  const char kAlphabet[] = "QoKkeErR0123456789;,.-+()*XYZABCJL \x0b\r\n\x01\xff";
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < n; ++i) {
    std::string s = seeds()[rng() % seeds().size()];
    const int edits = 1 + static_cast<int>(rng() % 6);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = s.empty() ? 0 : rng() % s.size();
      const char c = kAlphabet[rng() % (sizeof kAlphabet - 1)];
      switch (rng() % 5) {
        case 0:
          if (!s.empty()) s[pos] = c;
          break;
        case 1:
          s.insert(s.begin() + static_cast<std::ptrdiff_t>(pos), c);
          break;
        case 2:
          if (!s.empty()) s.erase(pos, 1);
          break;
        case 3:
          s.resize(pos);
          break;
        default:
          s += seeds()[rng() % seeds().size()].substr(0, rng() % 20);
          break;
      }
    }
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "melfa decoder fuzz: %ld mutated inputs, no invariant violated, %.2f s (%.0f inputs/s)\n", n,
      secs, n / secs);
  return 0;
}
#endif
