"""The offline reasoner's word lists: function words, attribute words and synonym groups.

The paper's failure analysis (§VI-D) traces most errors to the reasoner misreading the question.
An offline engine reads a question as words, so it needs to know which words carry no content
(stop words and the scaffolding of questions: "ever", "the person", "at some point"), which ones
describe an object's appearance (colour, material, pattern — the time-invariant attributes I^i of
§III), and which different words name the same room, object class or activity. The groups below
are written in lemma form (see ``text.lemma``) and are symmetric: every member of a group stands
for every other, with a lower weight than an exact match.

Synonyms apply only *when the graph says so*: a word is matched to its group only against the
graph's own vocabulary (room names, classes, captions, summaries), never invented as an answer.
"""

from __future__ import annotations

STOPWORDS: frozenset[str] = frozenset(
    [
        "a",
        "an",
        "the",
        "this",
        "that",
        "these",
        "those",
        "there",
        "here",
        "it",
        "its",
        "it's",
        "they",
        "them",
        "their",
        "theirs",
        "themselves",
        "i",
        "me",
        "my",
        "mine",
        "myself",
        "we",
        "us",
        "our",
        "ours",
        "you",
        "your",
        "yours",
        "he",
        "him",
        "his",
        "she",
        "her",
        "hers",
        "one",
        "ones",
        "be",
        "am",
        "is",
        "are",
        "was",
        "were",
        "been",
        "being",
        "do",
        "does",
        "did",
        "done",
        "doing",
        "have",
        "has",
        "had",
        "having",
        "can",
        "could",
        "will",
        "would",
        "shall",
        "should",
        "may",
        "might",
        "must",
        "of",
        "to",
        "in",
        "on",
        "at",
        "by",
        "for",
        "with",
        "from",
        "into",
        "onto",
        "upon",
        "about",
        "as",
        "than",
        "then",
        "so",
        "such",
        "too",
        "very",
        "and",
        "or",
        "but",
        "nor",
        "not",
        "no",
        "yes",
        "if",
        "because",
        "while",
        "whilst",
        "although",
        "though",
        "also",
        "just",
        "only",
        "what",
        "which",
        "who",
        "whom",
        "whose",
        "when",
        "where",
        "why",
        "how",
        "any",
        "some",
        "all",
        "each",
        "every",
        "both",
        "either",
        "neither",
        "other",
        "another",
        "own",
        "same",
        "s",
        "t",
        "d",
        "ll",
        "ve",
        "re",
        "m",
        "o",
        "y",
        "please",
        "ever",
        "actually",
        "really",
        "ok",
        "okay",
    ]
) | frozenset(
    [
        "during",
        "before",
        "after",
        "since",
        "until",
        "till",
        "while",
        "within",
        "through",
        "across",
        "under",
        "between",
        "among",
        "toward",
        "towards",
        "behind",
        "beside",
        "near",
        "via",
        "per",
    ]
)
"""Function words: never content, never part of an activity or object reference."""

SCAFFOLD: frozenset[str] = frozenset(
    [
        "person",
        "people",
        "someone",
        "somebody",
        "anyone",
        "anybody",
        "human",
        "user",
        "man",
        "woman",
        "guy",
        "lady",
        "robot",
        "see",
        "saw",
        "seen",
        "observe",
        "notice",
        "spot",
        "watch",
        "witness",
        "record",
        "capture",
        "time",
        "times",
        "moment",
        "moments",
        "occasion",
        "occasions",
        "point",
        "instance",
        "happen",
        "occur",
        "tell",
        "know",
        "remember",
        "recall",
        "show",
        "give",
        "list",
        "name",
        "find",
        "say",
        "think",
        "wonder",
        "mention",
        "report",
        "thing",
        "things",
        "something",
        "anything",
        "stuff",
        "item",
        "items",
        "object",
        "objects",
        "event",
        "events",
        "activity",
        "activities",
        "action",
        "actions",
        "seem",
        "appear",
        "way",
        "kind",
        "sort",
        "bit",
        "piece",
        "lot",
        "exactly",
        "approximately",
        "roughly",
        "around",
        "about",
        "almost",
        "nearly",
        "current",
        "currently",
        "now",
        "recently",
        "lately",
        "still",
        "already",
        "yet",
        "again",
        "once",
        "twice",
        "total",
        "altogether",
        "overall",
        "combined",
        "number",
        "count",
        "many",
        "much",
        "long",
        "often",
        "frequently",
        "usually",
        "typically",
        "commonly",
        "rarely",
        "seldom",
        "first",
        "last",
        "latest",
        "earliest",
        "final",
        "initial",
        "previous",
        "next",
        "most",
        "least",
        "data",
        "memory",
        "graph",
        "scene",
        "log",
        "map",
        "frame",
        "world",
        "coordinate",
        "coordinates",
        "record",
    ]
)
"""Question scaffolding: words about asking or about the observer, not about what happened."""

LIGHT_VERBS: frozenset[str] = frozenset(
    [
        "use",
        "utilize",
        "employ",
        "do",
        "have",
        "get",
        "handle",
        "interact",
        "involve",
        "touch",
        "deal",
        "engage",
        "go",
    ]
)
"""Verbs that say only "took part in": with an object they mean "an event involving it"."""

NEGATIONS: frozenset[str] = frozenset(
    ["not", "never", "no", "without", "nothing", "none", "nobody"]
)

COLOURS: dict[str, str] = {
    # word → canonical colour
    **{
        c: c
        for c in (
            "red",
            "blue",
            "green",
            "yellow",
            "orange",
            "purple",
            "pink",
            "brown",
            "black",
            "white",
            "grey",
            "silver",
            "gold",
            "beige",
            "cyan",
            "magenta",
            "teal",
            "turquoise",
            "navy",
            "maroon",
            "violet",
            "cream",
            "transparent",
            "clear",
        )
    },
    "gray": "grey",
    "crimson": "red",
    "scarlet": "red",
    "burgundy": "maroon",
    "golden": "gold",
    "lilac": "violet",
    "lavender": "violet",
    "tan": "beige",
    "ivory": "cream",
    "azure": "blue",
    "see-through": "transparent",
    "olive": "green",
    "lime": "green",
    "aqua": "cyan",
    "indigo": "blue",
    "rose": "pink",
    "amber": "orange",
    "khaki": "beige",
    "charcoal": "grey",
}
"""Colour words; a colour in a question must agree with the object's caption or attributes."""

COLOUR_FAMILY: dict[str, frozenset[str]] = {
    "navy": frozenset({"blue"}),
    "teal": frozenset({"blue", "green", "cyan"}),
    "turquoise": frozenset({"blue", "green", "cyan"}),
    "cyan": frozenset({"blue"}),
    "maroon": frozenset({"red", "brown"}),
    "violet": frozenset({"purple"}),
    "magenta": frozenset({"pink", "purple"}),
    "silver": frozenset({"grey"}),
    "cream": frozenset({"white", "beige"}),
    "beige": frozenset({"brown", "cream"}),
    "gold": frozenset({"yellow"}),
    "transparent": frozenset({"clear"}),
    "clear": frozenset({"transparent"}),
}
"""Colours that a careful speaker may still call by a neighbour's name ("navy" ~ "blue")."""

MATERIALS: dict[str, str] = {
    **{
        m: m
        for m in (
            "ceramic",
            "porcelain",
            "glass",
            "plastic",
            "metal",
            "steel",
            "aluminium",
            "wood",
            "paper",
            "cardboard",
            "leather",
            "fabric",
            "cotton",
            "wool",
            "rubber",
            "stone",
            "marble",
            "silicone",
            "bamboo",
            "clay",
            "iron",
            "copper",
            "brass",
            "chrome",
            "enamel",
        )
    },
    "wooden": "wood",
    "metallic": "metal",
    "stainless": "steel",
    "aluminum": "aluminium",
    "china": "porcelain",
    "earthenware": "ceramic",
    "stoneware": "ceramic",
    "glassy": "glass",
    "leathern": "leather",
    "woolen": "wool",
    "woollen": "wool",
    "paperboard": "cardboard",
}
"""Material words, mapped to a canonical material."""

MATERIAL_FAMILY: dict[str, frozenset[str]] = {
    "porcelain": frozenset({"ceramic"}),
    "ceramic": frozenset({"porcelain", "clay"}),
    "steel": frozenset({"metal"}),
    "aluminium": frozenset({"metal"}),
    "iron": frozenset({"metal"}),
    "copper": frozenset({"metal"}),
    "brass": frozenset({"metal"}),
    "chrome": frozenset({"metal"}),
    "metal": frozenset({"steel", "aluminium", "iron", "chrome"}),
    "clay": frozenset({"ceramic"}),
    "cardboard": frozenset({"paper"}),
    "bamboo": frozenset({"wood"}),
}

PATTERNS: dict[str, str] = {
    "striped": "stripe",
    "stripe": "stripe",
    "stripy": "stripe",
    "dotted": "dot",
    "dot": "dot",
    "spotted": "dot",
    "spot": "dot",
    "polka": "dot",
    "checkered": "check",
    "chequered": "check",
    "check": "check",
    "plaid": "check",
    "tartan": "check",
    "floral": "flower",
    "flower": "flower",
    "flowery": "flower",
    "plain": "plain",
    "patterned": "pattern",
    "pattern": "pattern",
    "printed": "print",
    "print": "print",
    "logo": "logo",
    "speckled": "speckle",
    "speckle": "speckle",
    "glossy": "glossy",
    "shiny": "glossy",
    "matte": "matte",
}
"""Pattern and finish words (stored by lemma-ish canonical form)."""

SIZES: frozenset[str] = frozenset(
    [
        "big",
        "large",
        "huge",
        "small",
        "little",
        "tiny",
        "tall",
        "short",
        "long",
        "wide",
        "narrow",
        "thin",
        "thick",
        "round",
        "square",
        "tiny",
        "mini",
        "heavy",
        "light",
        "empty",
        "full",
        "open",
        "closed",
        "new",
        "old",
        "dirty",
        "clean",
        "broken",
    ]
)
"""Other appearance words: they count as descriptors when the object's text has them."""

ROOM_GROUPS: tuple[frozenset[str], ...] = tuple(
    frozenset(group.split("|"))
    for group in (
        "kitchen|kitchenette|coffee room|break room|pantry|coffee corner|coffee area|"
        "coffee kitchen|tea room|tea kitchen|galley|cafeteria|canteen|kitchen area",
        "office|study|workroom|work room|workspace|work area|desk area|home office|cubicle",
        "living room|lounge|sitting room|family room|den|living area|common room",
        "bedroom|bed room|sleeping room|guest room|master bedroom",
        "bathroom|restroom|toilet|washroom|wc|lavatory|loo|shower room",
        "dining room|dining area|dinette|eating area",
        "hallway|corridor|hall|entrance|entryway|foyer|lobby|passage|entry|passageway",
        "meeting room|conference room|boardroom|seminar room",
        "laundry room|utility room|laundry",
        "lab|laboratory|workshop",
        "garage|carport",
        "storage room|storeroom|closet|store room|storage",
        "balcony|terrace|patio|porch|deck",
        "garden|yard|backyard",
    )
)
"""Names people use for the same room; "kitchen" finds a graph's "coffee room" only when the
graph has no room called "kitchen"."""

OBJECT_GROUPS: tuple[frozenset[str], ...] = tuple(
    frozenset(group.split("|"))
    for group in (
        "mug|cup|coffee cup|teacup|tea cup|coffee mug|tumbler",
        "bottle|water bottle|flask|thermos|canteen|drinking bottle|sports bottle|vacuum flask",
        "glass|drinking glass|tumbler",
        "laptop|computer|notebook computer|pc|macbook|chromebook|personal computer",
        "phone|cellphone|cell phone|smartphone|mobile|mobile phone|telephone|handset|iphone|cellular",
        "tv|television|telly|screen",
        "monitor|screen|display",
        "sofa|couch|settee",
        "trash can|bin|garbage can|wastebasket|trash bin|rubbish bin|waste bin|dustbin|trash",
        "fridge|refrigerator|icebox",
        "kettle|water kettle|electric kettle|water boiler",
        "coffee machine|coffee maker|espresso machine|coffeemaker|coffee brewer",
        "microwave|microwave oven",
        "oven|stove|cooker|range",
        "spectacles|eyeglasses",
        "key|keys|keychain",
        "remote|remote control|controller",
        "plate|dish",
        "pan|frying pan|skillet",
        "pot|saucepan|cooking pot",
        "book|novel",
        "backpack|bag|rucksack|knapsack",
        "handbag|purse|bag",
        "jacket|coat",
        "chair|seat|stool|armchair",
        "table|desk|counter|countertop|worktop|work surface",
        "lamp|light|light bulb",
        "headphones|headset|earphones|earbuds",
        "notebook|notepad|pad|journal",
        "box|carton|package|parcel",
        "sponge|scrubber|brush",
        "dish soap|soap|detergent|washing up liquid|dishwashing liquid",
        "tap|faucet",
        "plant|flower|pot plant|houseplant",
        "bowl|dish",
        "spoon|teaspoon|tablespoon",
        "towel|cloth|rag|dishcloth|tea towel",
        "keyboard|typing board",
        "mouse|computer mouse",
        "printer|copier",
        "charger|charging cable|power cable|cable",
        "umbrella|brolly",
        "magazine|newspaper|paper",
        "pen|pencil|marker",
        "glasses|spectacles|eyeglasses",
        "tablet|ipad",
        "cabinet|cupboard",
        "sink|basin|washbasin",
    )
)
"""Names for the same kind of object. "cup" finds a graph's mugs when no object is a cup."""

_DEVICES = (
    "coffee machine|kettle|laptop|computer|phone|smartphone|tablet|tv|television|monitor|"
    "microwave|fridge|refrigerator|toaster|printer|lamp|charger|headphones|keyboard|mouse|"
    "remote|oven|dishwasher|speaker|camera|fan|heater|radio|console|router|blender|vacuum"
)
_CONTAINERS = (
    "mug|cup|teacup|bottle|water bottle|glass|tumbler|flask|thermos|bowl|jar|box|lunch box|"
    "can|jug|pitcher|pot|kettle|basket|bin|bag|tin|carton|tupperware"
)
OBJECT_KINDS: dict[str, frozenset[str]] = {
    kind: frozenset(members.split("|"))
    for kinds, members in (
        ("device|appliance|gadget|electronics|electronic device|machine", _DEVICES),
        ("container|vessel|receptacle", _CONTAINERS),
        ("drinkware|drinking vessel", "mug|cup|teacup|glass|bottle|water bottle|tumbler|flask"),
        # not "dishes": "doing the dishes" is washing up, an activity
        ("crockery|tableware|dishware", "plate|bowl|mug|cup|teacup|glass|saucer"),
        (
            "furniture",
            "table|chair|desk|sofa|couch|shelf|bed|cabinet|counter|stool|bench|cupboard|"
            "drawer|wardrobe|armchair",
        ),
        ("stationery", "notebook|notepad|pen|pencil|marker|paper|folder|stapler"),
        (
            "utensil|kitchenware|kitchen utensil",
            "spoon|fork|knife|pan|pot|kettle|sponge|spatula|ladle|whisk|cutting board",
        ),
        ("cleaning supply|cleaning tool", "sponge|brush|cloth|towel|soap|dish soap|mop|broom"),
    )
    for kind in kinds.split("|")
}
"""Words for a kind of object, one-way: "which device" finds the graph's coffee machine and
laptop (when no object is called a device), but a "device" is never what "laptop" means."""

ACTIVITY_GROUPS: tuple[frozenset[str], ...] = tuple(
    frozenset(group.split("|"))
    for group in (
        "make coffee|brew|brew coffee|prepare coffee|coffee machine|espresso|brew espresso|"
        "pour coffee|fix coffee|get coffee|grab coffee",
        "make tea|brew tea|prepare tea|steep tea|tea bag|kettle tea|hot water tea|pour tea",
        "drink|sip|take a sip|have a drink|gulp|swallow|hydrate|coffee break|tea break",
        "work|use laptop|use computer|type|laptop|computer|keyboard|email|code|program|desk work|"
        "work at desk|write report|office work",
        "wash|clean|rinse|scrub|wipe|dishwasher|wash up|do dishes|dish|sponge",
        "clean|tidy|wipe|dust|vacuum|sweep|mop|tidy up|clean up",
        "eat|lunch break|have lunch|have breakfast|have dinner|snack|meal|lunch|breakfast|dinner|food|bite",
        "cook|prepare food|fry|stove|bake|cook meal|make food|make lunch|make dinner",
        "boil|boil water|heat water|kettle",
        "heat|warm|microwave|warm up|reheat",
        "read|book|magazine|newspaper|look through",
        "call|phone call|talk on the phone|make a call|phone|ring|dial|answer the phone|take a call",
        "talk|chat|discuss|converse|conversation|meeting|meet",
        "put|place|set|leave|drop|set down|put down|place down|rest|deposit|put away|store",
        "take|pick|pick up|grab|lift|fetch|collect|get|retrieve",
        "move|carry|bring|relocate|transfer|transport|shift",
        "open|unlock|open up",
        "close|shut|lock|close up",
        "turn on|switch on|power on|activate|start|boot|turn|switch",
        "turn off|switch off|power off|deactivate|shut down|shut off|stop",
        "fill|refill|pour|top up|fill up",
        "empty|pour out|drain|tip out",
        "throw away|discard|dispose|get rid of|trash|bin|rubbish|garbage|waste|litter|toss|"
        "throw out|take out the trash|take out the rubbish|chuck|dump",
        "take away|take out|carry away|carry out|remove|take along|leave carrying|"
        "take out of the room",
        "bring over|bring|fetch|deliver|bring in|carry in|hand over",
        "water plant|water|give water|pour water|watering can|sprinkle|look after plant|tend|care for plant",
        "watch|watch tv|television|tv|stream|video",
        "print|printer|copy|scan",
        "charge|plug|plug in|charger|recharge",
        "sit|sit down|seat|take a seat",
        "stand|stand up|get up|rise",
        "walk|enter|come in|arrive|walk in|come",
        "exit|leave room|go out|walk out|depart",
        "sleep|nap|rest|doze|lie down",
        "write|note|jot|scribble|sign",
        "dry|towel|wipe dry",
        "store|put away|stow|keep",
        "play|game|toy",
        "exercise|workout|train|stretch",
        "throw|toss",
        "check|inspect|look at|examine",
    )
)
"""Activity paraphrases: a phrase stands for its group's other phrases ("making coffee" ~
"brewing", "working" ~ "using the laptop")."""

NUMBER_WORDS: dict[str, int] = {
    w: i
    for i, w in enumerate(
        [
            "zero",
            "one",
            "two",
            "three",
            "four",
            "five",
            "six",
            "seven",
            "eight",
            "nine",
            "ten",
            "eleven",
            "twelve",
            "thirteen",
            "fourteen",
            "fifteen",
            "sixteen",
            "seventeen",
            "eighteen",
            "nineteen",
            "twenty",
        ]
    )
} | {
    "thirty": 30,
    "forty": 40,
    "forty-five": 45,
    "fifty": 50,
    "sixty": 60,
    "a": 1,
    "an": 1,
    "couple": 2,
    "few": 3,
    "several": 3,
    "half": 0,
}

STATE_WORDS: frozenset[str] = frozenset(
    [
        "on",
        "off",
        "open",
        "closed",
        "shut",
        "full",
        "empty",
        "running",
        "idle",
        "locked",
        "unlocked",
        "plugged",
        "unplugged",
        "charging",
        "dirty",
        "clean",
        "hot",
        "cold",
        "warm",
        "wet",
        "dry",
        "broken",
        "working",
    ]
)
"""Operational states (time-variant attributes V^i, §III) a yes/no question may ask about."""

DEVICE_VERBS: frozenset[str] = frozenset(
    ["run", "operate", "boil", "heat", "print", "spin", "cook", "bake", "play"]
)
"""Verbs of a device working ("how long did the dishwasher run?"): its state log answers them,
so they are never set aside as filler."""
SWITCH_VERBS: frozenset[str] = frozenset(["turn", "switch", "power", "flip", "shut"])
"""Verbs that with a particle ("turn ... on", "shut off") change a device's state."""
SWITCH_PARTICLES: dict[str, str] = {"on": "on", "off": "off", "down": "off", "up": "on"}
"""The state a switch verb's particle leads to."""
STATE_CHANGE_VERBS: dict[str, str] = {
    "open": "open",
    "close": "closed",
    "shut": "closed",
    "lock": "locked",
    "unlock": "unlocked",
    "plug": "plugged",
    "unplug": "unplugged",
    "activate": "on",
    "deactivate": "off",
}
"""Verbs whose occurrence is an object entering a state: "when was the laptop opened?" asks
for the time its state became "open", whether or not an event summary says so."""

PARTICLES: frozenset[str] = frozenset(
    [
        "up",
        "down",
        "out",
        "away",
        "back",
        "over",
        "off",
        "in",
        "on",
        "around",
        "along",
        "through",
        "aside",
        "together",
        "apart",
        "outside",
        "inside",
        "outdoors",
        "indoors",
    ]
)
"""Verb particles ("pick up", "bring over"): part of a phrase when the lexicon knows it,
otherwise too weak to require of an event."""

BEVERAGES: frozenset[str] = frozenset(
    [
        "coffee",
        "tea",
        "water",
        "juice",
        "milk",
        "soda",
        "beer",
        "wine",
        "espresso",
        "cappuccino",
        "latte",
        "cocoa",
        "smoothie",
    ]
)
FOODS: frozenset[str] = frozenset(
    [
        "lunch",
        "breakfast",
        "dinner",
        "snack",
        "meal",
        "food",
        "sandwich",
        "soup",
        "fruit",
        "apple",
        "banana",
        "cake",
        "cookie",
        "salad",
        "bread",
        "cereal",
        "pizza",
        "pasta",
    ]
)
CONSUMABLES: frozenset[str] = BEVERAGES | FOODS
"""What people eat and drink: the object of "drink"/"eat"/"have", soft unless contradicted."""

HYPERNYMS: dict[str, frozenset[str]] = {
    "beverage": BEVERAGES,
    "refreshment": BEVERAGES,
    "liquid": BEVERAGES,
    "hot drink": frozenset({"coffee", "tea", "espresso", "cappuccino", "latte", "cocoa"}),
    "food": FOODS,
    "meal": frozenset({"lunch", "breakfast", "dinner", "meal"}),
    "snack": frozenset({"snack", "fruit", "apple", "banana", "cake", "cookie"}),
}
"""Words for a kind of thing that summaries name by its members: a question's "beverage" is
the "tea" or "coffee" of an event. One-way, unlike the groups: "tea" is no "beverage" of coffee."""


OCCURRENCE_NOUNS: frozenset[str] = frozenset(
    [
        "session",
        "stretch",
        "bout",
        "spell",
        "round",
        "stint",
        "occasion",
        "instance",
        "episode",
        "go",
        "turn",
        "run",
        "sitting",
        "visit",
    ]
)
"""Nouns that count or bound occasions of something else ("my longest laptop session"): they
name no activity of their own, so a graph that never says "session" still answers."""

CATENATIVE_VERBS: frozenset[str] = frozenset(
    [
        "manage",
        "try",
        "attempt",
        "happen",
        "bother",
        "tend",
        "seem",
        "appear",
        "continue",
        "remember",
        "forget",
        "need",
        "want",
        "intend",
        "mean",
        "decide",
        "actually",
    ]
)
"""Verbs that take another verb ("did I manage to make coffee"): the other verb is the event."""
