# Second independent parser set (split indep2_dev), session 19. Written by another separate
# writer (a helper who saw no project file: only the label space, the 14 categories with their
# parts, default parts and which are large, and the labelling conventions in prose), 200 items
# in one go. All 200 are a development set: scored first untouched (docs/parser.md, "Session
# 19"), then its misses read and worked on. The held-out measure stays instructions_indep_test.yaml.
instructions:
- text: "grab the mug"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic]
- text: "Could you pick up the blue coffee mug for me, please?"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [polite, question, colour]
- text: "pikc up the mgu"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "not the bowl, the mug - grab it by the handle"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, reference_object]
- text: "take the mug next to the kettle and put it in the sink"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [reference_object, follow_up]
- text: "with your left hand, lift the mug by its body"
  object: mug
  parts: [body]
  mode: single
  arm: left
  status: SUCCESS
  split: indep2_dev
  tags: [arm]
- text: "the handle's chipped so hold the mug around its body"
  object: mug
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part]
- text: "grab my mug but not by the handle, it's cracked"
  object: mug
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, mentioned_part]
- text: "hold the mug with both hands, one on the handle and one around the body"
  object: mug
  parts: [handle, body]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [two_parts, dual_cue]
- text: "fetch that chunky white mug by the grip"
  object: mug
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym, colour]
- text: "mug, handle, right hand"
  object: mug
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep2_dev
  tags: [terse, arm]
- text: "Fetch me the mug with the cat print, the one beside the bottle, and hold it by the body so I can take the handle"
  object: mug
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [long, mentioned_part, reference_object]
- text: "pick up the frying pan"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic]
- text: "grab the skillet by the handle and put it on the hob"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym, follow_up, british]
- text: "frypan - get it"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym, terse]
- text: "lift the pan by its body, the handle is too hot to hold"
  object: pan
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part]
- text: "Would you mind passing me the non-stick pan on the left?"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [polite, question, position]
- text: "frying pna, by the handel"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "take the cast iron skillet with both hands - one on the handle, one under the body"
  object: pan
  parts: [handle, body]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [two_parts, dual_cue, synonym]
- text: "use your right arm to grab the pan"
  object: pan
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep2_dev
  tags: [arm]
- text: "the big aluminium pan behind the kettle, grab it"
  object: pan
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [reference_object, british, size]
- text: "grip the frying pan on the body, don't use the handle"
  object: pan
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, mentioned_part]
- text: "pick up the pot"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic, large_default]
- text: "lift the cooking pot by both handles"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [count, dual_cue]
- text: "grab one of the pot's handles"
  object: pot
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [count]
- text: "take the lid off the pot"
  object: pot
  parts: [lid]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [lid, large_single_part]
- text: "the pot's lid is rattling, just carry the pot by its handles to the counter"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part, follow_up]
- text: "With your right hand, grab the stockpot by a handle"
  object: pot
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep2_dev
  tags: [arm, synonym, count]
- text: "hold the pot with two hands: the lid in one and a handle in the other"
  object: pot
  parts: [lid, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [two_parts, dual_cue]
- text: "could you move the big red pot on the left onto the stove?"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question, colour, position, size]
- text: "grab teh pot by its handels"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "lift the dutch oven using either handle"
  object: pot
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym, count]
- text: "use both arms on the pot, left on one handle and right on the other"
  object: pot
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [dual_cue, count]
- text: "grab the kettle"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic]
- text: "the spout is hot, so take the kettle by its handle"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part]
- text: "pick up the teapot by its lid"
  object: kettle
  parts: [lid]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym]
- text: "Please hand me the electric kettle from beside the toaster"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [polite, reference_object]
- text: "ketle, handle pls"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo, terse]
- text: "hold the kettle by the spout"
  object: kettle
  parts: [spout]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [part]
- text: "pour from the teapot using both hands - one on the handle, the other holding the lid down"
  object: kettle
  parts: [handle, lid]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [two_parts, dual_cue, synonym]
- text: "left hand: kettle, by the body"
  object: kettle
  parts: [body]
  mode: single
  arm: left
  status: SUCCESS
  split: indep2_dev
  tags: [arm, terse]
- text: "lift the stainless kettle and pour some water into the mug"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [follow_up, reference_object]
- text: "take the kettle but stay away from the spout and the lid"
  object: kettle
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, mentioned_part]
- text: "tea kettle - grab it by the lid please, the handle's broken"
  object: kettle
  parts: [lid]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part, synonym]
- text: "grab the knife"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic]
- text: "pick up the bread knife, and don't touch the blade"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, mentioned_part]
- text: "hand me the chef's knife by the handle please"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [polite]
- text: "hold the knife by its blade"
  object: knife
  parts: [blade]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [part]
- text: "grb the knfie"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "take the paring knife next to the cutting board with your right hand"
  object: knife
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep2_dev
  tags: [arm, reference_object]
- text: "the blade is sharp, be careful, grab the knife by the hilt"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part, synonym]
- text: "could you fetch the big kitchen knife for me?"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question, size]
- text: "pick up the cleaver by its handle and pass it over"
  object: knife
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym, follow_up]
- text: "take the knife by the flat of the blade"
  object: knife
  parts: [blade]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [part]
- text: "grap the knife by teh blade"
  object: knife
  parts: [blade]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "pick up the spatula"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic]
- text: "grab the spatual by the handle"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "hold the spatula by its head"
  object: spatula
  parts: [head]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [part]
- text: "hand me the fish slice"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym, british]
- text: "take the spatula by the flat end"
  object: spatula
  parts: [head]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym]
- text: "with your left gripper, take the rubber spatula"
  object: spatula
  parts: [handle]
  mode: single
  arm: left
  status: SUCCESS
  split: indep2_dev
  tags: [arm]
- text: "grab the spatula that's lying in the pan"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [reference_object]
- text: "the head is greasy so pick the spatula up by the handle"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part]
- text: "could you get the wooden spatula and stir the pot with it?"
  object: spatula
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question, follow_up, reference_object]
- text: "grab the spatula with two hands - the handle and the head"
  object: spatula
  parts: [handle, head]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [two_parts, dual_cue]
- text: "grab the hammer"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic]
- text: "pick up the claw hammer by its head"
  object: hammer
  parts: [head]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [part, synonym]
- text: "hammar, pick it up"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "take the hammer by the grip, not the head"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, synonym]
- text: "hand me the hammer lying next to the screwdriver"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [reference_object]
- text: "use your right hand to pick up the hammer"
  object: hammer
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep2_dev
  tags: [arm]
- text: "hold the hammer with both hands - one on the handle, one on the head"
  object: hammer
  parts: [handle, head]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [two_parts, dual_cue]
- text: "Would you lift the heavy hammer by its metal end?"
  object: hammer
  parts: [head]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question, synonym]
- text: "fetch the hammer and give it to me, I need to hang a picture"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [long, follow_up]
- text: "snatch that hammer"
  object: hammer
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [verb]
- text: "grab the bottle"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic]
- text: "pick up the water bottle by its body"
  object: bottle
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [part]
- text: "take the bottle by the top"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym]
- text: "lfit the bottel"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "hold the bottle around the middle, not by the cap"
  object: bottle
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, synonym]
- text: "unscrew the bottle: hold the body with one hand and the cap with the other"
  object: bottle
  parts: [body, cap]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [two_parts, dual_cue]
- text: "get the green wine bottle from behind the bowl"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [colour, reference_object]
- text: "could you pass the bottle by its lid?"
  object: bottle
  parts: [cap]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question, synonym]
- text: "with your left arm, pick up the ketchup bottle"
  object: bottle
  parts: [cap]
  mode: single
  arm: left
  status: SUCCESS
  split: indep2_dev
  tags: [arm]
- text: "the cap is loose so grab the bottle by its body"
  object: bottle
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part]
- text: "pick up the bowl"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic]
- text: "grab the cereal bowl by the edge"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym]
- text: "lift the bowl by its body"
  object: bowl
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [part]
- text: "take the bowl with both hands"
  object: bowl
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [dual_cue]
- text: "grab the bwol by the rim"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "Could you hand me the mixing bowl sitting next to the kettle?"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question, reference_object]
- text: "the rim is wet, hold the bowl from underneath by its body"
  object: bowl
  parts: [body]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part]
- text: "pick up the small bowl with your right hand"
  object: bowl
  parts: [rim]
  mode: single
  arm: right
  status: SUCCESS
  split: indep2_dev
  tags: [arm, size]
- text: "grab the bowl and put the spatula in it"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [follow_up, reference_object]
- text: "not the mug, the bowl - take it by the brim"
  object: bowl
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, synonym]
- text: "pick up the basin"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic, large_default]
- text: "lift the wash basin by the rim with both arms"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [dual_cue]
- text: "grab the tub by its edge"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [synonym, large_default]
- text: "take the basin with one hand by the rim"
  object: basin
  parts: [rim]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [count, single_cue]
- text: "could you carry the plastic basin full of water to the sink?"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question, follow_up]
- text: "basen pls"
  object: basin
  parts: [rim]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo, terse]
- text: "hold the basin by its body with both hands"
  object: basin
  parts: [body]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [dual_cue, part]
- text: "with the left hand, grab the washing basin by the rim"
  object: basin
  parts: [rim]
  mode: single
  arm: left
  status: SUCCESS
  split: indep2_dev
  tags: [arm]
- text: "the rim is slippery so lift the basin from the body"
  object: basin
  parts: [body]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part]
- text: "pick up the keyboard"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic, large_default]
- text: "grab the keybaord"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "lift the keyboard by the base, don't press any keys"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, mentioned_part]
- text: "with your right hand, pick up the keyboard"
  object: keyboard
  parts: [base]
  mode: single
  arm: right
  status: SUCCESS
  split: indep2_dev
  tags: [arm]
- text: "move the wireless keyboard next to the laptop over to the shelf"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [reference_object, follow_up]
- text: "grab the Logitech keyboard with one hand"
  object: keyboard
  parts: [base]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [brand, count, single_cue]
- text: "hold the keyboard by its keys using both hands"
  object: keyboard
  parts: [keys]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [dual_cue, part]
- text: "could you carry the mechanical keyboard to the other desk?"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question]
- text: "pick up the laptop"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic, large_default]
- text: "grab the labtop"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo]
- text: "lift the MacBook carefully and set it on the tray"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [brand, reference_object, follow_up]
- text: "hold the laptop by the base, not the screen"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation]
- text: "take the laptop by its screen with one hand"
  object: laptop
  parts: [screen]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [single_cue, part]
- text: "with your left arm, grab the laptop"
  object: laptop
  parts: [base]
  mode: single
  arm: left
  status: SUCCESS
  split: indep2_dev
  tags: [arm]
- text: "Can you pick the laptop up by its bottom with both hands?"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question, synonym, dual_cue]
- text: "the screen is fragile, so carry the laptop from the base"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part]
- text: "grab the thinkpad by its keyboard part"
  object: laptop
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [brand, synonym, hard]
- text: "pick up the tray"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic, large_default]
- text: "grab the serving tray by both handles"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [count, dual_cue]
- text: "take just one of the tray's handles"
  object: tray
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [count]
- text: "lift the tray by its base"
  object: tray
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [part]
- text: "tary, carry it to the table"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo, follow_up]
- text: "with your right hand, grab the tray by a handle"
  object: tray
  parts: [handle]
  mode: single
  arm: right
  status: SUCCESS
  split: indep2_dev
  tags: [arm, count]
- text: "carry the tray with the mugs on it over to the sink"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [reference_object, follow_up]
- text: "hold the tray from underneath, not by the handles"
  object: tray
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, synonym]
- text: "Could you lift the wooden tray by its two handles?"
  object: tray
  parts: [handle, handle]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [question, count]
- text: "grab the screwdriver"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [basic]
- text: "pick up the phillips screwdriver by the handle"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [brand]
- text: "hold the screwdriver by its shaft"
  object: screwdriver
  parts: [shaft]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [part]
- text: "screwdiver pls"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [typo, terse]
- text: "take the flathead screwdriver, don't grab the metal shaft"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [negation, mentioned_part]
- text: "hand me the screwdriver next to the hammer"
  object: screwdriver
  parts: [handle]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [reference_object]
- text: "with your left hand pick up the screwdriver by the shank"
  object: screwdriver
  parts: [shaft]
  mode: single
  arm: left
  status: SUCCESS
  split: indep2_dev
  tags: [arm, synonym]
- text: "grab the screwdriver with both hands: one on the handle, the other on the shaft"
  object: screwdriver
  parts: [handle, shaft]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [two_parts, dual_cue]
- text: "the handle is covered in oil, so take the screwdriver by the metal stem"
  object: screwdriver
  parts: [shaft]
  mode: single
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [mentioned_part, synonym]
- text: "pick up the stapler"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "grab the scissors by the handles"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, part]
- text: "hand me the banana next to the bowl"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, reference_object]
- text: "could you pass me my phone, it's beside the laptop?"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, question, reference_object]
- text: "take the wrench by its handle"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "grab the pliers"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "pick up the sponge and wipe the tray"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, reference_object]
- text: "lift the cutting board"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "get the toaster"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "hand me a fork"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "grab the wooden spoon from the pot"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, reference_object]
- text: "pick up the whisk"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "take the ladle by its handle"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, hard]
- text: "fetch the tape measure"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "grab the cordless drill with both hands"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, dual_cue]
- text: "pick up the apple"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "grab the computer mouse next to the keyboard"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, reference_object, hard]
- text: "could you get me a plate?"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, question]
- text: "lift the toolbox"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object]
- text: "grab teh remote contol"
  object: ""
  parts: []
  mode: single
  arm: null
  status: UNKNOWN_OBJECT
  split: indep2_dev
  tags: [unknown_object, typo]
- text: "pick up the mug by its spout"
  object: mug
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "grab the skillet by its lid"
  object: pan
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part, synonym]
- text: "lift the pot by the spout"
  object: pot
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "take the knife by its lid"
  object: knife
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "hold the spatula by the cap"
  object: spatula
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "grab the hammer by its spout"
  object: hammer
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "pick up the bottle using its handle"
  object: bottle
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "Could you grab the bowl by the handle?"
  object: bowl
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part, question]
- text: "lift the basin by its handles"
  object: basin
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "grab the keyboard by its handle"
  object: keyboard
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "pick up the laptop by the handle"
  object: laptop
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "take the tray by its lid"
  object: tray
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "grab the screwdriver by its rim"
  object: screwdriver
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "lift the keyboard by the screen"
  object: keyboard
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part]
- text: "grab the mug by its cap please"
  object: mug
  parts: []
  mode: single
  arm: null
  status: NO_PART
  split: indep2_dev
  tags: [no_part, polite]
- text: ""
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, empty]
- text: "hello robot"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, greeting]
- text: "asdfjkl;"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, nonsense]
- text: "grab the handle"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, part_only]
- text: "pick it up"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, no_object]
- text: "take the lid"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, part_only]
- text: "what's the weather like today?"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, question]
- text: "nimm bitte die Tasse"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, not_english]
- text: "coge el cuchillo por el mango"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, not_english]
- text: "thanks, that's all"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid]
- text: "pick up"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, no_object]
- text: "grab the red one on the left"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, no_object, colour]
- text: "lift it with both hands"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, no_object, dual_cue]
- text: "???"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, nonsense]
- text: "take it by the rim"
  object: ""
  parts: []
  mode: single
  arm: null
  status: INVALID_REQUEST
  split: indep2_dev
  tags: [invalid, part_only]
- text: "grab the mug or the bowl"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous]
- text: "pick up either the knife or the spatula, I don't mind"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous]
- text: "hand me the pan or the pot, whichever is closer"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous]
- text: "take the hammer and the screwdriver"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous, two_objects]
- text: "grab the keyboard or the laptop"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous]
- text: "could you fetch the kettle or the bottle?"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous, question]
- text: "lift the tray or the basin"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous]
- text: "pick up the bottle or mug, either works"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous]
- text: "grab the spatula or the pan by the handle"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous, part]
- text: "get me the basin or the pot, both are fine"
  object: ""
  parts: []
  mode: single
  arm: null
  status: AMBIGUOUS
  split: indep2_dev
  tags: [ambiguous]
- text: "retrieve the keyboard from under the monitor"
  object: keyboard
  parts: [base]
  mode: dual
  arm: null
  status: SUCCESS
  split: indep2_dev
  tags: [reference_object, large_default, verb]
