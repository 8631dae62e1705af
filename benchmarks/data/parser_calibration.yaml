# Calibration data for the embedded parser's embedding path (docs/parser.md, "Calibration").
# Written by hand, disjoint from benchmarks/data/instructions.yaml: no word here occurs in any
# instruction of the evaluation set, and none is in config/vocabulary.yaml, so each one must be
# resolved by embeddings.
# Key words do not occur anywhere in the evaluation set (checked by test/unit/test_vocabulary.py).  Thresholds and the synonym/description mix are chosen on this file.
#   objects: word -> category, or null for an object that is not in the vocabulary
#   parts:   (category, phrase) -> part, or null for a part the category does not have
objects:
  # positives
  demitasse: mug
  cuppa: mug
  fryer: pan
  sauteuse: pan
  braiser: pot
  cookpot: pot
  roaster: pot
  hotpot: pot
  pressure cooker: pot
  teakettle: kettle
  coffeepot: kettle
  water boiler: kettle
  tea urn: kettle
  stiletto: knife
  switchblade: knife
  scalpel: knife
  jackknife: knife
  dirk: knife
  bayonet: knife
  pancake turner: spatula
  spreader: spatula
  maul: hammer
  sledge: hammer
  jackhammer: hammer
  carafe: bottle
  flagon: bottle
  vial: bottle
  jerrycan: bottle
  phial: bottle
  bowlful: bowl
  soup plate: bowl
  washtub: basin
  footbath: basin
  dishpan: basin
  trough: basin
  typewriter: keyboard
  netbook: laptop
  thinkpad: laptop
  baking sheet: tray
  trencher: tray
  flathead: screwdriver
  # negatives: household objects that are not in the vocabulary
  whisk: null
  ladle: null
  tongs: null
  peeler: null
  grater: null
  chisel: null
  handsaw: null
  drill: null
  tablet: null
  television: null
  printer: null
  cushion: null
  towel: null
  apple: null
  potato: null
  doll: null
  football: null
  shampoo: null
  toothpaste: null
  comb: null
  pencil: null
  colander: null
  sieve: null
  funnel: null
  teaspoon: null
  chopsticks: null
  broom: null
  mop: null
  clamp: null
  spanner: null
  padlock: null
  rolling pin: null
  glass: null
  tumbler: null
  mouse: null
  lamp: null
  clock: null
  glove: null
  hat: null
  camera: null
parts:
  - [mug, ring, handle]
  - [mug, finger hole, handle]
  - [pan, long stick, handle]
  - [pan, frying area, body]
  - [bowl, opening, rim]
  - [basin, upper boundary, rim]
  - [keyboard, underside, base]
  - [tray, underside, base]
  - [bottle, plug, cap]
  - [mug, saucer, null]
  - [spatula, scoop, null]
  - [knife, sheath, null]
  - [kettle, pouring tube, spout]
  - [kettle, carrying bar, handle]
  - [knife, point, blade]
  - [knife, steel part, blade]
  - [knife, wooden part, handle]
  - [knife, tang, handle]
  - [spatula, flat part, head]
  - [spatula, stick, handle]
  - [hammer, peen, head]
  - [bottle, neck, null]
  - [bottle, stopper plug, cap]
  - [bottle, label, body]
  - [bowl, outside wall, body]
  - [basin, drain, null]
  - [keyboard, buttons row, keys]
  - [keyboard, cable, null]
  - [laptop, touchscreen, screen]
  - [laptop, underside, base]
  - [laptop, trackpad, null]
  - [tray, carrying slot, handle]
  - [screwdriver, steel rod, shaft]
