# Colour and variant of display names that share one Malmo type, as Malmo's schema
# spells them (Types.xsd Colour / Variation). DrawBlock/DrawItem take them as attributes;
# NearbyEntities reports them for dropped items (colour, variation); Grid does not.
colour:
  "black banner": BLACK
  "red banner": RED
  "green banner": GREEN
  "brown banner": BROWN
  "blue banner": BLUE
  "purple banner": PURPLE
  "cyan banner": CYAN
  "light gray banner": SILVER
  "gray banner": GRAY
  "pink banner": PINK
  "lime banner": LIME
  "yellow banner": YELLOW
  "light blue banner": LIGHT_BLUE
  "magenta banner": MAGENTA
  "orange banner": ORANGE
  "white banner": WHITE
  "white carpet": WHITE
  "orange carpet": ORANGE
  "magenta carpet": MAGENTA
  "light blue carpet": LIGHT_BLUE
  "yellow carpet": YELLOW
  "lime carpet": LIME
  "pink carpet": PINK
  "gray carpet": GRAY
  "light gray carpet": SILVER
  "cyan carpet": CYAN
  "purple carpet": PURPLE
  "blue carpet": BLUE
  "brown carpet": BROWN
  "green carpet": GREEN
  "red carpet": RED
  "black carpet": BLACK
  "red dye": RED
  "green dye": GREEN
  "purple dye": PURPLE
  "cyan dye": CYAN
  "light gray dye": SILVER
  "gray dye": GRAY
  "pink dye": PINK
  "lime dye": LIME
  "yellow dye": YELLOW
  "light blue dye": LIGHT_BLUE
  "magenta dye": MAGENTA
  "orange dye": ORANGE
  "white stained glass": WHITE
  "orange stained glass": ORANGE
  "magenta stained glass": MAGENTA
  "light blue stained glass": LIGHT_BLUE
  "yellow stained glass": YELLOW
  "lime stained glass": LIME
  "pink stained glass": PINK
  "gray stained glass": GRAY
  "light gray stained glass": SILVER
  "cyan stained glass": CYAN
  "purple stained glass": PURPLE
  "blue stained glass": BLUE
  "brown stained glass": BROWN
  "green stained glass": GREEN
  "red stained glass": RED
  "black stained glass": BLACK
  "white stained glass pane": WHITE
  "orange stained glass pane": ORANGE
  "magenta stained glass pane": MAGENTA
  "light blue stained glass pane": LIGHT_BLUE
  "yellow stained glass pane": YELLOW
  "lime stained glass pane": LIME
  "pink stained glass pane": PINK
  "gray stained glass pane": GRAY
  "light gray stained glass pane": SILVER
  "cyan stained glass pane": CYAN
  "purple stained glass pane": PURPLE
  "blue stained glass pane": BLUE
  "brown stained glass pane": BROWN
  "green stained glass pane": GREEN
  "red stained glass pane": RED
  "black stained glass pane": BLACK
  "white terracotta": WHITE
  "orange terracotta": ORANGE
  "magenta terracotta": MAGENTA
  "light blue terracotta": LIGHT_BLUE
  "yellow terracotta": YELLOW
  "lime terracotta": LIME
  "pink terracotta": PINK
  "gray terracotta": GRAY
  "light gray terracotta": SILVER
  "cyan terracotta": CYAN
  "purple terracotta": PURPLE
  "blue terracotta": BLUE
  "brown terracotta": BROWN
  "green terracotta": GREEN
  "red terracotta": RED
  "black terracotta": BLACK
  "white wool": WHITE
  "orange wool": ORANGE
  "magenta wool": MAGENTA
  "light blue wool": LIGHT_BLUE
  "yellow wool": YELLOW
  "lime wool": LIME
  "pink wool": PINK
  "gray wool": GRAY
  "light gray wool": SILVER
  "cyan wool": CYAN
  "purple wool": PURPLE
  "blue wool": BLUE
  "brown wool": BROWN
  "green wool": GREEN
  "red wool": RED
  "black wool": BLACK
  "ink sac": BLACK
  "cocoa beans": BROWN
  "lapis lazuli": BLUE
  "bone meal": WHITE
variant:
  "oak leaves": oak
  "spruce leaves": spruce
  "birch leaves": birch
  "jungle leaves": jungle
  "acacia leaves": acacia
  "dark oak leaves": dark_oak
  "oak log": oak
  "spruce log": spruce
  "birch log": birch
  "jungle log": jungle
  "acacia log": acacia
  "dark oak log": dark_oak
  "infested cobblestone": cobblestone
  "infested stone bricks": stone_brick
  "infested mossy stone bricks": mossy_brick
  "infested cracked stone bricks": cracked_brick
  "infested chiseled stone bricks": chiseled_brick
  "oak planks": oak
  "spruce planks": spruce
  "birch planks": birch
  "jungle planks": jungle
  "acacia planks": acacia
  "dark oak planks": dark_oak
  "poppy": poppy
  "blue orchid": blue_orchid
  "allium": allium
  "azure bluet": houstonia
  "red tulip": red_tulip
  "orange tulip": orange_tulip
  "white tulip": white_tulip
  "pink tulip": pink_tulip
  "oxeye daisy": oxeye_daisy
  "oak sapling": oak
  "spruce sapling": spruce
  "birch sapling": birch
  "jungle sapling": jungle
  "acacia sapling": acacia
  "dark oak sapling": dark_oak
  "stone": stone
  "granite": granite
  "polished granite": smooth_granite
  "diorite": diorite
  "polished diorite": smooth_diorite
  "andesite": andesite
  "polished andesite": smooth_andesite
  "oak wood slab": oak
  "spruce wood slab": spruce
  "birch wood slab": birch
  "jungle wood slab": jungle
  "acacia wood slab": acacia
  "dark oak wood slab": dark_oak
  "dandelion": dandelion
