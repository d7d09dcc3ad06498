// ann::writeRtnn / readRtnn — an RTNN in a saved state (annevo/state_io.h).
//
// Written: section "rtnn"; incount, outcount, nextId; every neuron in
// neurons() order (id, type, activation, theta as exact bits); every link in
// links() order (from, to, weight as exact bits); every neuron's state. The
// network read back is sameNetwork() with the written one, has the same
// nextId() and states, and so steps to bit-identical outputs.
#pragma once

#include "ann/rtnn.h"
#include "annevo/state_io.h"

namespace ann {

void writeRtnn(annevo::StateWriter& out, const RTNN& net);

// Throws annevo::UserError (naming the reader's source and the byte) for a
// truncated or corrupt network: a neuron type or activation out of range,
// inputs and outputs not at the front, a duplicate id, a link breaking R1-R3
// or naming a missing neuron, a network failing RTNN::checkInvariants().
RTNN readRtnn(annevo::StateReader& in);

}  // namespace ann
