// Conversion between CanFrame and the kernel's struct can_frame (linux/can.h), for the
// transports that carry kernel frames: CanSocket and LocalBus.
#pragma once

#include <linux/can.h>

#include "canopen/frame.h"

namespace occ::canopen {

can_frame ToKernel(const CanFrame& f);
// Error frames keep their class bits in `id`; 29-bit ids are marked `extended`.
CanFrame FromKernel(const can_frame& k);

}  // namespace occ::canopen
