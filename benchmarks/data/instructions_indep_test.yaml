# Independent parser set, test part (split indep_test), session 18. Written by a separate writer who
# saw only the label space (the 14 categories and their parts, default parts, which are large)
# and the labelling conventions of docs/parser.md in prose: no parser code, no other set, no
# synonym list. 200 items were written together and dealt at random, stratified by status and
# category, into dev (80: its misses may be read and worked on) and test (120: scored only,
# never read while the parser is changed). One mechanical relabel after writing, by the rule of
# config/vocabulary.yaml (`repeated`: only a pot's and a tray's handles are two instances): a
# dual request on a basin's rim or a keyboard's or laptop's base lists the part once (the two
# arms split one region), where the writer's conventions had listed it twice (7 dev, 12 test).
instructions:
- text: "grab the notebook computer with both hands"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [synonym, dual_cue]
- text: "wrap your gripper around the middle of the mug"
  object: mug
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [unusual_word]
- text: "grab the computer mouse next to the keyboard"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object, reference_object]
- text: "grab the keybaord"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [typo]
- text: "with your right hand lift the mixing bowl by the rim"
  object: bowl
  parts: [rim]
  mode: single
  arm: right
  status: SUCCESS
  split: indep_test
  tags: [arm]
- text: "grab the laptpo"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [typo]
- text: "lift the wash basin using both your left and right arms"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [arm, dual_cue]
- text: "hammer pls"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [terse]
- text: "with your right arm lift the tray by either handle"
  object: tray
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep_test
  tags: [arm, count]
- text: "pick up the stockpot"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [synonym, large_default]
- text: "hand me the power drill by its grip"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object]
- text: "pick up the laptop or the keyboard with both hands"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep_test
  tags: [ambiguous, dual_cue]
- text: "hand me my phone"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object]
- text: "pick up the bowl"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plain]
- text: "grab the pen lying on the keyboard"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object, reference_object]
- text: "grab the cup by the blade"
  object: mug
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part, synonym]
- text: "Nimm den Becher am Henkel"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_test
  tags: [invalid, non_english]
- text: "with the left arm grab the kettle, but not by the spout"
  object: kettle
  parts: [handle]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_test
  tags: [negation, arm]
- text: "carry the serving tray by its handles"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [synonym]
- text: "fetch the tongs from the drawer"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object]
- text: "tea tray - both hands"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [terse, dual_cue]
- text: "hold the hammer by the head"
  object: hammer
  parts: [head]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plain]
- text: "pick up the bowll"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [typo]
- text: "pick up the mug by its spout"
  object: mug
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part]
- text: "with one hand, hold the laptop by its screen"
  object: laptop
  parts: [screen]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [single_cue]
- text: "pick up the basin under the tray"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [reference_object, large_default]
- text: "fetch the frying pan that is behind the bowl"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [reference_object, synonym]
- text: "skillet, please"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [synonym, terse, polite]
- text: "could you lift the steel kettle by its spout?"
  object: kettle
  parts: [spout]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [polite, attributes]
- text: "could you hand me the soup bowl that's on the tray?"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [reference_object, polite]
- text: "hold the spatula with two hands, one on the handle and one on the head"
  object: spatula
  parts: [handle, head]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [two_parts, dual_cue]
- text: "take the screwdriver by its lid"
  object: screwdriver
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part]
- text: "grab the knife by its lid"
  object: knife
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part]
- text: "pick it up"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_test
  tags: [invalid]
- text: "grab the tray or the basin"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep_test
  tags: [ambiguous]
- text: "Please fetch one of the bowls with one hand"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plural, single_cue, polite]
- text: "grab teh mug by the handel"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [typo]
- text: "pick up the screwdriver next to the hammer, not by the shaft"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [negation, reference_object]
- text: "pick up the basn"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [typo]
- text: "Take the small non-stick pan from the drying rack, then set it down on the counter next to the stove"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [long, attributes]
- text: "pick up either the pan or the pot"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep_test
  tags: [ambiguous]
- text: "pick up the banana"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object]
- text: "Pick up the blue mug by the handle."
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plain, attributes]
- text: "grab the screwdiver"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [typo]
- text: "hold the bottle by the body"
  object: bottle
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plain]
- text: "after you move the bowl, pick up the knife"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [reference_object]
- text: "lift the black keyboard by its frame using both arms"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [unusual_word, dual_cue, attributes]
- text: "grab the pot by the lid"
  object: pot
  parts: [lid]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [single_cue]
- text: "use the left arm to pick up the tray"
  object: tray
  parts: [handle]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_test
  tags: [arm]
- text: "grab the handle"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_test
  tags: [invalid, part_only]
- text: "lift the book next to the laptop"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object, reference_object]
- text: "take the wooden tray using both of your arms, by the handles"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [dual_cue, attributes]
- text: "grab the spatula by its flat end"
  object: spatula
  parts: [head]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [unusual_word]
- text: "prends la tasse par l'anse"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_test
  tags: [invalid, non_english]
- text: "pick up the stapler"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object]
- text: "hold the bowl by its cap"
  object: bowl
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part]
- text: "hold the cup by its body, not the handle"
  object: mug
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [synonym, negation]
- text: "lift the laptop by its bottom half"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [same_place, large_default]
- text: "grab the bottle by the screw cap"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [unusual_word]
- text: "Please grab the hammer by the grip"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [polite, same_place]
- text: "grab the hamer"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [typo]
- text: "grab the ladle by its handle"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object]
- text: "take the spoon out of the mug"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object, reference_object]
- text: "take the wireless keyboard with one hand, don't press the keys"
  object: keyboard
  parts: [base]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [single_cue, negation, mentioned_part]
- text: "lift the tray with one hand on a handle and the other under the base"
  object: tray
  parts: [handle, base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [two_parts]
- text: "with your left arm pick up the pot by its blade"
  object: pot
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part, arm]
- text: "fetch the small yellow screwdriver from the tray"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [reference_object, attributes]
- text: "grab the knfe by the handle"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [typo]
- text: "hold the screwdriver with both hands, one on the handle and one on the shaft"
  object: screwdriver
  parts: [handle, shaft]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [two_parts, dual_cue]
- text: "pick up the basin by the rim using one hand"
  object: basin
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [single_cue]
- text: "using your right arm, pick up the soup pot by either handle"
  object: pot
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep_test
  tags: [arm, count]
- text: "lift the cardboard box with both arms"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object, dual_cue]
- text: "grab the bottle around its middle, not by the cap"
  object: bottle
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [negation]
- text: "take the hammer or the screwdriver"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep_test
  tags: [ambiguous]
- text: "pick up the knife, not by the blade"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [negation]
- text: "with your right arm pick up the hammer from the toolbox"
  object: hammer
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep_test
  tags: [arm]
- text: "grab the cleaver by its handle"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [synonym]
- text: "take the chef's knife by the grip"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [same_place]
- text: "the blade"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_test
  tags: [invalid, part_only, terse]
- text: "with your right arm, pick up the keyboard"
  object: keyboard
  parts: [base]
  mode: single
  arm: right
  status: SUCCESS
  split: indep_test
  tags: [arm]
- text: "pick up the laptop"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [large_default]
- text: "with your left arm, pick up the plastic bottle by its body"
  object: bottle
  parts: [body]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_test
  tags: [arm, attributes]
- text: "grab the flathead screwdriver by its handle"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [attributes]
- text: "grab the pot with your left and right arms"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [dual_cue, arm]
- text: "hold the pot by its cover"
  object: pot
  parts: [lid]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [same_place, single_cue]
- text: "take the kettle by its handle - careful, the spout is hot"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [mentioned_part]
- text: "grab the kettle around its body"
  object: kettle
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plain]
- text: "pick up the bottle"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plain]
- text: "grab the computer keyboard with both hands"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [dual_cue]
- text: "Please pick up the keyboard with your left arm"
  object: keyboard
  parts: [base]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_test
  tags: [arm, polite]
- text: "Hold the cast iron skillet with both hands: one on the handle, one on the body"
  object: pan
  parts: [handle, body]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [two_parts, dual_cue, synonym]
- text: "with your left hand, pick up the rubber spatula by the handle"
  object: spatula
  parts: [handle]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_test
  tags: [arm, attributes]
- text: "pick up the small red bowl to the left of the pot"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [attributes, reference_object]
- text: "hold the lid with both hands"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_test
  tags: [invalid, part_only, dual_cue]
- text: "Take the white mug with both hands, one on the handle and the other around the body"
  object: mug
  parts: [handle, body]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [two_parts, dual_cue, attributes]
- text: "raise the basin"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [large_default]
- text: "Grab the kettel"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [typo]
- text: "take the pancake turner"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [synonym]
- text: "take the laptop by the base, don't grab the screen"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [negation, large_default]
- text: "lift the laptop by the handle"
  object: laptop
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part]
- text: "pick up the screwdriver"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plain]
- text: "pick up the pot next to the kettle"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [reference_object, large_default]
- text: "pick up the pan with one hand"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [single_cue]
- text: "grab the basin with both hands, one on the rim and one on the body"
  object: basin
  parts: [rim, body]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [two_parts]
- text: "pick up the kettle"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plain]
- text: "With your right arm, hand me the small paring knife from the cutting board"
  object: knife
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep_test
  tags: [arm, attributes]
- text: "use your left arm to take the pan off the stove by its handle"
  object: pan
  parts: [handle]
  mode: single
  arm: left
  status: SUCCESS
  split: indep_test
  tags: [arm]
- text: "pick up the wrench by the handle with your right arm"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep_test
  tags: [unknown_object, arm]
- text: "lift the tray by its screen"
  object: tray
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part]
- text: "take the wine bottle by its lid"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [same_place]
- text: "pick up the spatula next to the frying pan by its handle, please"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [reference_object, polite]
- text: "pick up the red one on the left"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_test
  tags: [invalid, attributes]
- text: "use your left arm to grab it"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_test
  tags: [invalid, arm]
- text: "pick up the rubber mallet, not by its head"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [negation, synonym]
- text: "take the spatula but don't touch the head, it's greasy"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [negation, mentioned_part]
- text: "grab the hammer by its spout"
  object: hammer
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part]
- text: "I need one of the mugs from the shelf - grab it by the handle, the body might still be hot"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep_test
  tags: [plural, mentioned_part, long]
- text: "hand me the knife or the spatula, I don't mind which"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep_test
  tags: [ambiguous]
- text: "grab the keyboard by its spout"
  object: keyboard
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep_test
  tags: [no_part]
- text: "grab it by the handle please"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep_test
  tags: [invalid, polite]
