# The outcome codes of every grasp_msgs service and of the PlanGrasp action, documented once
# (as moveit_msgs/MoveItErrorCodes). Services and the action carry one of these in their
# `uint8 status` field next to a human-readable `string message`; the payload of a response is
# valid only on SUCCESS. Decide from the code, never from the message text.
# Each code says whether sending the same request again can help ("retry: yes" = a transient
# condition of the graph or the scene; "retry: no" = the request or the world must change).
# grasp_nodes.status.Status mirrors these values and the retry flags (a test checks both).

# The request was served; the payload is valid. retry: no
uint8 SUCCESS=0
# A field of the request is malformed or out of range (empty text, NaN pose, wrong frame). retry: no
uint8 INVALID_REQUEST=1
# No sensor data yet, or the latest frame is too old (camera not publishing). retry: yes
uint8 NO_DATA=2
# The object is not in the vocabulary, or not in view. retry: no
uint8 UNKNOWN_OBJECT=3
# The instruction or the scene fits more than one reading (two mugs, no attribute). retry: no
uint8 AMBIGUOUS=4
# The object has no such part, or the part is not visible. retry: no
uint8 NO_PART=5
# No grasp candidate survived the filters (sampling is random: a new seed may find one). retry: yes
uint8 NO_GRASP=6
# No candidate (or pair) has a collision-free inverse-kinematics solution. retry: no
uint8 NO_IK=7
# The deadline passed before the answer was complete (a longer deadline may help). retry: yes
uint8 TIMEOUT=8
# A peer service of the graph is not up (a node still starting or down). retry: yes
uint8 UNAVAILABLE=9
# A bug or unexpected failure inside the graph (logged with a traceback). retry: no
uint8 INTERNAL=10
# The client canceled the goal before it finished (PlanGrasp action only). retry: yes
uint8 CANCELED=11
# The node's queue of waiting requests is full: the request was answered at once and not started
# (plan_grasp holds a bounded queue, see docs/reliability.md). Retry after a back-off. retry: yes
uint8 BUSY=12
