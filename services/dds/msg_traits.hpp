// Maps each generated message type to its fastddsgen PubSubType, so typed writers and
// readers can register their type without the caller naming it twice.
#pragma once

#include "egomi_msgs/CommonPubSubTypes.h"
#include "egomi_msgs/EStopPubSubTypes.h"
#include "egomi_msgs/EndEffectorPubSubTypes.h"
#include "egomi_msgs/GripperPubSubTypes.h"
#include "egomi_msgs/HealthPubSubTypes.h"
#include "egomi_msgs/ImagePubSubTypes.h"
#include "egomi_msgs/JointsPubSubTypes.h"
#include "egomi_msgs/SparksPubSubTypes.h"
#include "egomi_msgs/PromptPubSubTypes.h"
#include "egomi_msgs/ResetPubSubTypes.h"
#include "egomi_msgs/RecorderPubSubTypes.h"
#include "egomi_msgs/VrPubSubTypes.h"

namespace egomi::dds {

template <class T>
struct PubSubTypeOf;

#define EGOMI_DDS_MESSAGE(Name)                      \
  template <>                                        \
  struct PubSubTypeOf<egomi::msg::Name> {            \
    using type = egomi::msg::Name##PubSubType;       \
  };

EGOMI_DDS_MESSAGE(Pose)
EGOMI_DDS_MESSAGE(ImageVga)
EGOMI_DDS_MESSAGE(ImageHd)
EGOMI_DDS_MESSAGE(EeState)
EGOMI_DDS_MESSAGE(EeTarget)
EGOMI_DDS_MESSAGE(JointState)
EGOMI_DDS_MESSAGE(JointCommand)
EGOMI_DDS_MESSAGE(GripperCommand)
EGOMI_DDS_MESSAGE(GripperState)
EGOMI_DDS_MESSAGE(VrFrame)
EGOMI_DDS_MESSAGE(KeyframeSet)
EGOMI_DDS_MESSAGE(Health)
EGOMI_DDS_MESSAGE(EStop)
EGOMI_DDS_MESSAGE(Prompt)
EGOMI_DDS_MESSAGE(DriverReset)
EGOMI_DDS_MESSAGE(RecorderCommand)

#undef EGOMI_DDS_MESSAGE

}  // namespace egomi::dds
