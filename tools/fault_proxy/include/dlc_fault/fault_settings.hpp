#pragma once
// What the fault proxy does to the datagrams of one direction: probabilities of each fault and
// the delay. All probabilities are per datagram, in [0, 1].
#include <string>

namespace dlc::fault {

struct FaultSettings {
  double loss = 0;       // the datagram is dropped
  double duplicate = 0;  // a second copy is sent too
  double reorder = 0;    // the datagram is held back reorder_ms, so later ones overtake it
  double corrupt = 0;    // one bit at a random position is flipped
  double delay_ms = 0;   // every datagram is delayed this long ...
  double jitter_ms = 0;  // ... plus a uniform draw in [0, jitter_ms]
  double reorder_ms = 5;

  bool any() const {
    return loss > 0 || duplicate > 0 || reorder > 0 || corrupt > 0 || delay_ms > 0 || jitter_ms > 0;
  }
};

// Empty when the settings are usable, else what is wrong ("loss = 1.5 is not in [0, 1]").
std::string validate(const FaultSettings& s);
// "loss 20% dup 10% reorder 10% corrupt 5% delay 2+3 ms"; "none" when nothing is set.
std::string describe(const FaultSettings& s);

}  // namespace dlc::fault
