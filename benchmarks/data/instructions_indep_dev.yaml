# Independent parser set, dev part (split indep_dev), session 18. Written by a separate writer who
# saw only the label space (the 14 categories and their parts, default parts, which are large)
# and the labelling conventions of docs/parser.md in prose: no parser code, no other set, no
# synonym list. 200 items were written together and dealt at random, stratified by status and
# category, into dev (80: its misses may be read and worked on) and test (120: scored only,
# never read while the parser is changed). One mechanical relabel after writing, by the rule of
# config/vocabulary.yaml (`repeated`: only a pot's and a tray's handles are two instances): a
# dual request on a basin's rim or a keyboard's or laptop's base lists the part once (the two
# arms split one region), where the writer's conventions had listed it twice (7 dev, 12 test).
instructions:
- text: "lift the pot with one hand on the lid and the other on a handle"
  object: pot
  parts: [lid, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [two_parts]
- text: "grab the bottle with both hands - body in one, cap in the other"
  object: bottle
  parts: [body, cap]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [two_parts, dual_cue]
- text: "Carefully take the kitchen knife lying beside the pan by its grip and keep clear of the blade"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [mentioned_part, reference_object, long]
- text: "Please carry the big steel pot over to the sink, holding it by both handles"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [polite, long, attributes]
- text: "grab the mug or the bowl"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep_dev
  tags: [ambiguous]
- text: "hello robot"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_dev
  tags: [invalid]
- text: "take the screwdriver by the grip"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [same_place]
- text: "I've finished typing, so could you pick up the keyboard next to the laptop and put it on the shelf"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [long, polite, reference_object]
- text: "pick up the silver laptop that is behind the keyboard"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [reference_object, attributes]
- text: "pick up the fryin pan"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [typo]
- text: "grab the coffee cup"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [synonym]
- text: "carry the plastic washtub by the edge with two hands"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [synonym, same_place, dual_cue]
- text: "grab the bowl around its body, don't touch the rim"
  object: bowl
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [negation]
- text: "The nail is in, so hand me the hammer lying next to the screwdriver and then go back to the start position"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [reference_object, long]
- text: "could you please hand me the mug that's sitting next to the kettle?"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [polite, reference_object]
- text: "could you get me the cup or maybe the teapot?"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep_dev
  tags: [ambiguous, synonym, polite]
- text: "lift"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_dev
  tags: [invalid, terse]
- text: "hold the kettle by the lid"
  object: kettle
  parts: [lid]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [plain]
- text: "grab the cooking pot by one of its handles"
  object: pot
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [count, synonym]
- text: "The pan handle is greasy, so pick the pan up by its body instead"
  object: pan
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [mentioned_part]
- text: "take the bowl by its body"
  object: bowl
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [plain]
- text: "hold the keyboard by the keys with one hand"
  object: keyboard
  parts: [keys]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [single_cue]
- text: "grab the skillet by its cap"
  object: pan
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_dev
  tags: [no_part, synonym]
- text: "With your right hand, lift the mug on the left by its handle"
  object: mug
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep_dev
  tags: [arm, attributes]
- text: "grab the water bottle by its cap"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [synonym]
- text: "lift the pan by the grip"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [same_place]
- text: "grab the tub"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [synonym, large_default]
- text: "hand me the teapot that's to the right of the mugs"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [synonym, reference_object]
- text: "hold the bottle by the blade"
  object: bottle
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_dev
  tags: [no_part]
- text: "grab the screwdriver by its metal shaft with your right hand"
  object: screwdriver
  parts: [shaft]
  mode: single
  arm: right
  status: SUCCESS
  split: indep_dev
  tags: [arm, attributes]
- text: "hand me the thing with the spout"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_dev
  tags: [invalid, part_only]
- text: "grab the frying pan by its handle"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [synonym]
- text: "pick up the knife"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [plain]
- text: "pick up the wash basin by its rim with both hands"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [dual_cue]
- text: "lift the heavy hammer with both hands, one on the handle and one on the head"
  object: hammer
  parts: [handle, head]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [two_parts, dual_cue, attributes]
- text: "grab the kettle by its blade"
  object: kettle
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_dev
  tags: [no_part]
- text: "take that thing over there"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_dev
  tags: [invalid]
- text: "pick up the keyboard"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [large_default]
- text: "hold the spatula by the head"
  object: spatula
  parts: [head]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [plain]
- text: "Once the mug is out of the way, fetch the soda bottle that was standing behind it"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [reference_object, long]
- text: "lift the pot with both hands by its handles"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [dual_cue]
- text: "grab the sponge beside the basin"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_dev
  tags: [unknown_object, reference_object]
- text: "grab the mallet by its handle"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [synonym]
- text: "with both hands, lift the basin by the screen"
  object: basin
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_dev
  tags: [no_part, dual_cue]
- text: "Grip the tea kettle with two hands, handle first and then the spout"
  object: kettle
  parts: [handle, spout]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [two_parts, dual_cue]
- text: "grab the tary"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [typo]
- text: "fetch the spatual"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [typo]
- text: "grab the tray by one handle"
  object: tray
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [count]
- text: "asdf jkl;"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_dev
  tags: [invalid, gibberish]
- text: "pick up the bowl by its handle"
  object: bowl
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_dev
  tags: [no_part]
- text: "hold the laptop with both hands, one on the base and one on the display"
  object: laptop
  parts: [base, screen]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [two_parts, same_place]
- text: "take the TV remote off the table"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_dev
  tags: [unknown_object]
- text: "Grab the knife with one hand"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [single_cue]
- text: "pick up the apple from the bowl"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_dev
  tags: [unknown_object, reference_object]
- text: "lift the keyboard by its base"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [large_default]
- text: "hold the screwdriver by the shaft"
  object: screwdriver
  parts: [shaft]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [plain]
- text: "pick up the botle"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [typo]
- text: "grab the scissors"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_dev
  tags: [unknown_object]
- text: "with your left arm, hand me the screwdriver"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_dev
  tags: [arm]
- text: "with your left arm pick up the laptop"
  object: laptop
  parts: [base]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_dev
  tags: [arm]
- text: "grab the salad bowl by its edge"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [same_place]
- text: "pick up the tray"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [large_default]
- text: "pick up the tape measure"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_dev
  tags: [unknown_object]
- text: "pick up the fork next to the knife"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_dev
  tags: [unknown_object, reference_object]
- text: "grab the teapot by its handle"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [synonym]
- text: "pick up the spatula"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [plain]
- text: "pick up the spatula by the spout"
  object: spatula
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_dev
  tags: [no_part]
- text: "could you grab the whisk for me?"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_dev
  tags: [unknown_object, polite]
- text: "..."
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_dev
  tags: [invalid, empty]
- text: "hold the bread knife by its blade"
  object: knife
  parts: [blade]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [plain]
- text: "hold the cereal bowl by the lip"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [same_place]
- text: "grab the flipper by its handle"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [synonym]
- text: "hold the pliers by the handles with both hands"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_dev
  tags: [unknown_object, dual_cue]
- text: "pick up the tray with the mugs on it"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [reference_object, large_default]
- text: "left arm. mug. handle."
  object: mug
  parts: [handle]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_dev
  tags: [terse, arm]
- text: "lift the kettle or the bottle"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep_dev
  tags: [ambiguous]
- text: "with your left arm, grab the basin by its rim"
  object: basin
  parts: [rim]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_dev
  tags: [arm]
- text: "take the claw hammer by its shaft"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_dev
  tags: [same_place]
- text: "with your right hand, lift the laptop by its lid"
  object: laptop
  parts: [screen]
  mode: single
  arm: right
  status: SUCCESS
  split: indep_dev
  tags: [arm, same_place]
- text: "please pick up the"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_dev
  tags: [invalid]
