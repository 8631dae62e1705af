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
#   mass_kg: the real mass range of the category, kg (sources in docs/judge.md); the planner asks
#            the grasp(s) to carry the upper end (dual: pairs that cannot are rejected)
#   description: optional short gloss ("a mug: a drinking cup with a handle ..."); the parser
#                embeds it to match words that are not synonyms
# parts.<name>.synonyms: words that name a part, shared across categories
# same_place: {part word: part} other categories' part names for one of this category's parts
#             (a hammer has no "shaft": the word means its handle; a bottle's "lid" is its cap)
# parts.<name>.one_hand: a part one hand holds even on a large object (a pot's lid)
# parts.<name>.description: optional short gloss of the part, embedded like the category ones
categories:
  mug:
    parts: [body, handle]
    synonyms: [mug, cup, coffee mug, tea cup, teacup, coffee cup, beaker]
    large: false
    default_part: handle
    mass_kg: [0.118, 0.40]    # YCB plastic mug .. ceramic 250-400 g (docs/judge.md)
    description: "a mug: a drinking cup with a handle, for hot coffee or tea"
  pan:
    parts: [body, handle]
    synonyms: [pan, frying pan, skillet, saucepan, frypan, wok]
    large: false
    default_part: handle
    mass_kg: [0.45, 0.95]     # everyday pans 1-2 lb .. YCB skillet 0.950
    description: "a pan: a shallow flat metal cooking pan with one long handle, for frying food on a stove"
  pot:
    parts: [body, handle, lid]
    same_place: {cap: lid}
    repeated: [handle]
    synonyms: [pot, cooking pot, stockpot, casserole, dutch oven, cauldron]
    large: true
    default_part: handle
    mass_kg: [1.0, 2.1]       # stamped-aluminium pots (library 1.70-2.09)
    description: "a pot: a deep round cooking vessel with two side handles and a lid, for boiling soup or pasta"
  kettle:
    parts: [body, handle, spout, lid]
    same_place: {cap: lid}
    synonyms: [kettle, teapot, tea kettle, water kettle]
    large: false
    default_part: handle
    mass_kg: [1.0, 1.5]       # unsourced: the library's range
    description: "a kettle: a vessel with a spout, a handle and a lid, for boiling water or brewing tea"
  knife:
    parts: [blade, handle]
    same_place: {shaft: handle}
    synonyms: [knife, kitchen knife, chef knife, cleaver, blade]
    large: false
    default_part: handle
    mass_kg: [0.031, 0.17]    # YCB table knife .. 8-inch chef's knife
    description: "a knife: a hand tool with a thin metal blade and a handle, for cutting, slicing or stabbing"
  spatula:
    parts: [head, handle]
    same_place: {shaft: handle}
    synonyms: [spatula, turner, flipper, scraper]
    large: false
    default_part: handle
    mass_kg: [0.05, 0.10]     # YCB spatula 0.0515 .. the library's
    description: "a spatula: a kitchen utensil with a broad flat head on a long handle, for turning pancakes or burgers"
  hammer:
    parts: [head, handle]
    same_place: {shaft: handle}
    synonyms: [hammer, mallet, claw hammer]
    large: false
    default_part: handle
    mass_kg: [0.60, 0.90]     # YCB hammer 0.665 .. the library's
    description: "a hammer: a tool with a heavy metal head on a handle, for driving nails or hitting things"
  bottle:
    parts: [body, cap]
    same_place: {lid: cap}
    synonyms: [bottle, water bottle, flask, jar]
    large: false
    default_part: cap
    mass_kg: [0.24, 1.13]     # part-empty .. YCB bleach bottle 1.131
    description: "a bottle: a container with a narrow neck and a cap, for carrying water, wine, milk or other drinks"
  bowl:
    parts: [body, rim]
    synonyms: [bowl, dish, soup bowl, salad bowl]
    large: false
    default_part: rim
    description: "a bowl: a small round deep dish, for serving soup, cereal, salad or dessert"
  basin:
    parts: [body, rim]
    synonyms: [basin, washbasin, tub, wash tub, sink bowl]
    large: true
    default_part: rim
    mass_kg: [1.3, 1.8]       # unsourced: the library's range
    description: "a basin: a large open tub or sink that holds water, for washing or bathing"
  keyboard:
    parts: [base, keys]
    synonyms: [keyboard, computer keyboard, keypad]
    large: true
    default_part: base
    mass_kg: [0.5, 0.65]      # unsourced: the library's range
    description: "a keyboard: a computer input device with rows of keys to press"
  laptop:
    parts: [base, screen]
    synonyms: [laptop, notebook computer, notebook, macbook]
    large: true
    default_part: base
    mass_kg: [1.36, 2.72]     # thin-and-light laptops 3-6 lb
    description: "a laptop: a notebook computer that folds open, with a screen and a keyboard"
  tray:
    parts: [base, handle]
    repeated: [handle]
    synonyms: [tray, serving tray, platter, box, crate]
    large: true
    default_part: handle
    description: "a tray: a flat platter with raised edges and two handles, used to carry plates, cups and food"
  screwdriver:
    parts: [handle, shaft]
    synonyms: [screwdriver, driver]
    large: false
    default_part: handle
    description: "a screwdriver: a hand tool with a handle and a thin metal shaft whose tip turns screws"
parts:
  handle:
    synonyms: [handle, handles, grip, handgrip, hand grip, lug, lugs, ear, ears, haft, hilt, helve]
    description: "the handle: the part you hold it by with your hand"
  body:
    synonyms: [body, side, sides, wall, outside, main part, belly]
    description: "the body: the main outer part of the object"
  lid:
    synonyms: [lid, cover, top cover]
    one_hand: true
    description: "the lid: the removable cover on top of a container"
  spout:
    synonyms: [spout, nozzle, beak, snout]
    description: "the spout: the narrow tube that liquid is poured out of"
  blade:
    synonyms: [blade, edge, cutting edge]
    description: "the blade: the thin flat metal cutting part"
  head:
    synonyms: [head, end, face, business end]
    description: "the head: the wide or heavy working end, at the far end of the handle"
  cap:
    synonyms: [cap, top, stopper, cork, screw cap]
    one_hand: true
    description: "the cap: the small screw-on top that seals the opening"
  rim:
    synonyms: [rim, edge, lip, brim, border]
    description: "the rim: the round upper edge around the opening"
  base:
    synonyms: [base, bottom, bottom half, chassis, body, frame]
    description: "the base: the bottom part that it rests on"
  keys:
    synonyms: [keys, keycaps, buttons]
    description: "the keys: the buttons you press"
  screen:
    synonyms: [screen, display, monitor, lid]
    description: "the screen: the flat display that shows the picture"
  shaft:
    synonyms: [shaft, stem, rod, tip]
    description: "the shaft: the long thin metal rod"
colours: [red, green, blue, yellow, white, black, grey, gray, orange, purple, pink, brown, silver]
