# Fresh held-out parser set (session 6), written by hand before the parser changes of that
# session and kept apart from instructions.yaml (generated) and parser_calibration.yaml:
# nothing was tuned on it. Kinds (tags): same_place (a part word another category uses for
# the same place), count (an explicit number of handles), one_hand_part (a part that needs
# one hand on a large object), mentioned_part (a second clause names a part without asking
# for it), plain (ordinary phrasing). Labels follow docs/parser.md.
instructions:
- text: "pick up the hammer by its shaft"
  object: hammer
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - same_place
- text: "hold the spatula by the shaft"
  object: spatula
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - same_place
- text: "grab the knife by the shaft, not the blade"
  object: knife
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - same_place
- text: "take the bottle by the lid"
  object: bottle
  parts:
  - cap
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - same_place
- text: "grasp the water bottle at its lid"
  object: bottle
  parts:
  - cap
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - same_place
- text: "pick up the kettle by its cap"
  object: kettle
  parts:
  - lid
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - same_place
- text: "pick the mallet up by its shaft"
  object: hammer
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - same_place
- text: "hold the jar by the lid"
  object: bottle
  parts:
  - cap
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - same_place
- text: "lift the pot by one handle"
  object: pot
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - count
- text: "grab the tray by a single handle"
  object: tray
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - count
- text: "pick up the pot using one of its handles"
  object: pot
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - count
- text: "hold the cooking pot by either handle"
  object: pot
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - count
- text: "use one hand to lift the pot by a handle"
  object: pot
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - count
- text: "grab the tray by one of the handles"
  object: tray
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - count
- text: "lift the pot by both handles"
  object: pot
  parts:
  - handle
  - handle
  mode: dual
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - count
- text: "carry the tray by its two handles"
  object: tray
  parts:
  - handle
  - handle
  mode: dual
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - count
- text: "lift the pot by its handles"
  object: pot
  parts:
  - handle
  - handle
  mode: dual
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - count
- text: "lift the pot by its lid"
  object: pot
  parts:
  - lid
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - one_hand_part
- text: "pick up the kettle by the lid"
  object: kettle
  parts:
  - lid
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - one_hand_part
- text: "hold the pot by the lid with one hand"
  object: pot
  parts:
  - lid
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - one_hand_part
- text: "take the kettle by its handle, the spout is hot"
  object: kettle
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - mentioned_part
- text: "grab the mug by the handle because the body is hot"
  object: mug
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - mentioned_part
- text: "pick up the pan by the handle; the body is greasy"
  object: pan
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - mentioned_part
- text: "hold the knife by the handle since the blade is sharp"
  object: knife
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - mentioned_part
- text: "pick up the hammer by its handle, its head is heavy"
  object: hammer
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - mentioned_part
- text: "take the spatula by its handle, the head is dirty"
  object: spatula
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - mentioned_part
- text: "pick up the teapot by its handle, mind the spout"
  object: kettle
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - mentioned_part
- text: "lift the kettle by the handle and not the spout"
  object: kettle
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - mentioned_part
- text: "lift the basin with both hands by the rim"
  object: basin
  parts:
  - rim
  mode: dual
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "grab the laptop by its lid with both hands"
  object: laptop
  parts:
  - screen
  mode: dual
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "pick up the keyboard"
  object: keyboard
  parts:
  - base
  mode: dual
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "pick up the screwdriver by the shaft"
  object: screwdriver
  parts:
  - shaft
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "take the screwdriver by its grip"
  object: screwdriver
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "grasp the bottle by its cap"
  object: bottle
  parts:
  - cap
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "pick up the mug by its handle with your left hand"
  object: mug
  parts:
  - handle
  mode: single
  arm: left
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "hold the frying pan by the grip with the right arm"
  object: pan
  parts:
  - handle
  mode: single
  arm: right
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "grab the saucepan by the handle"
  object: pan
  parts:
  - handle
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "grab the hammer by the head"
  object: hammer
  parts:
  - head
  mode: single
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "lift the wash basin by its rim with both arms"
  object: basin
  parts:
  - rim
  mode: dual
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
- text: "carry the serving tray with both hands"
  object: tray
  parts:
  - handle
  - handle
  mode: dual
  arm: null
  status: SUCCESS
  split: fresh
  tags:
  - plain
