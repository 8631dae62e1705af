# The shared vocabulary of object categories and their functional parts.
# The object library (grasp_nodes.objects), the instruction parser and the grounding
# network all read this one file, so they always agree. Users extend it here.
#
# categories.<name>:
#   parts:     semantic part names; the index is the per-triangle / per-point part label
#   repeated:  parts that occur more than once on one instance (e.g. a pot's two handles)
#   synonyms:  words and phrases that name this category
#   large:     true if the object is normally lifted with both arms (DUAL by default)
#   default_part: the part grasped when the instruction names none (null: whole object)
# parts.<name>.synonyms: words that name a part, shared across categories
categories:
  mug:
    parts: [body, handle]
    synonyms: [mug, cup, coffee mug, tea cup, teacup, coffee cup, beaker]
    large: false
    default_part: handle
  pan:
    parts: [body, handle]
    synonyms: [pan, frying pan, skillet, saucepan, frypan, wok]
    large: false
    default_part: handle
  pot:
    parts: [body, handle, lid]
    repeated: [handle]
    synonyms: [pot, cooking pot, stockpot, casserole, dutch oven, cauldron]
    large: true
    default_part: handle
  kettle:
    parts: [body, handle, spout, lid]
    synonyms: [kettle, teapot, tea kettle, water kettle]
    large: false
    default_part: handle
  knife:
    parts: [blade, handle]
    synonyms: [knife, kitchen knife, chef knife, cleaver, blade]
    large: false
    default_part: handle
  spatula:
    parts: [head, handle]
    synonyms: [spatula, turner, flipper, scraper]
    large: false
    default_part: handle
  hammer:
    parts: [head, handle]
    synonyms: [hammer, mallet, claw hammer]
    large: false
    default_part: handle
  bottle:
    parts: [body, cap]
    synonyms: [bottle, water bottle, flask, jar]
    large: false
    default_part: cap
  bowl:
    parts: [body, rim]
    synonyms: [bowl, dish, soup bowl, salad bowl]
    large: false
    default_part: rim
  basin:
    parts: [body, rim]
    synonyms: [basin, washbasin, tub, wash tub, sink bowl]
    large: true
    default_part: rim
  keyboard:
    parts: [base, keys]
    synonyms: [keyboard, computer keyboard, keypad]
    large: true
    default_part: base
  laptop:
    parts: [base, screen]
    synonyms: [laptop, notebook computer, notebook, macbook]
    large: true
    default_part: base
  tray:
    parts: [base, handle]
    repeated: [handle]
    synonyms: [tray, serving tray, platter, box, crate]
    large: true
    default_part: handle
  screwdriver:
    parts: [handle, shaft]
    synonyms: [screwdriver, driver]
    large: false
    default_part: handle
parts:
  handle: {synonyms: [handle, handles, grip, handgrip, hand grip, lug, lugs, ear, ears, haft, hilt, helve]}
  body: {synonyms: [body, side, sides, wall, outside, main part, belly]}
  lid: {synonyms: [lid, cover, top cover]}
  spout: {synonyms: [spout, nozzle, beak, snout]}
  blade: {synonyms: [blade, edge, cutting edge]}
  head: {synonyms: [head, end, face, business end]}
  cap: {synonyms: [cap, top, stopper, cork, screw cap]}
  rim: {synonyms: [rim, edge, lip, brim, border]}
  base: {synonyms: [base, bottom, bottom half, chassis, body, frame]}
  keys: {synonyms: [keys, keycaps, buttons]}
  screen: {synonyms: [screen, display, monitor, lid]}
  shaft: {synonyms: [shaft, stem, rod, tip]}
colours: [red, green, blue, yellow, white, black, grey, gray, orange, purple, pink, brown, silver]
