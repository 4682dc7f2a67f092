# The scenery of the `built` town (mission.world: built): the flat ground, the walls where the
# navigation maze is blocked, and one floor per location.
#
# The agent's block_obs grid reports the name of every block it sees and each one counts as a
# sighting of the items of that Malmo type, so no scenery block the agent can see (y >= 3) may
# be the Malmo type (truth.xlsx id_block) of any item: they are all double slabs, which no
# truth.xlsx row names. Variants are the values Malmo's schema allows (Types.xsd Variation).
# tests/test_mission_xml_town.py pins both rules.

# FlatWorldGenerator layers, bottom (y = 0) to top; the top one is the ground the agent walks
# on, at y = 3. Block names are Minecraft's registry names, as flat presets of version 3 accept.
generator:
  layers:
    - [1, bedrock]
    - [2, dirt]
    - [1, double_stone_slab]     # smooth stone double slab: the streets
  biome: 1                       # plains

wall:
  type: double_stone_slab2       # red sandstone double slab
  height: 2                      # a player cannot jump a 2-block wall (jump apex 1.25 blocks)

# One floor per location, drawn at y = 3 over its rectangle. There are 9 looks for 18 locations,
# so a look is shared only by locations far apart (and never on the low map).
floors:
  landfill:    {type: double_stone_slab, variant: cobblestone}
  lake:        {type: purpur_double_slab}
  restaurant:  {type: double_wooden_slab, variant: acacia}
  brewery:     {type: double_wooden_slab, variant: dark_oak}
  house:       {type: double_wooden_slab, variant: birch}
  church:      {type: double_stone_slab, variant: stone_brick}
  farm:        {type: double_wooden_slab, variant: jungle}
  gas station: {type: double_wooden_slab, variant: spruce}
  store:       {type: double_wooden_slab, variant: oak}
  school:      {type: purpur_double_slab}
  office:      {type: double_stone_slab, variant: cobblestone}
  bedroom:     {type: double_wooden_slab, variant: acacia}
  museum:      {type: double_wooden_slab, variant: dark_oak}
  garden:      {type: double_wooden_slab, variant: jungle}
  hospital:    {type: double_wooden_slab, variant: spruce}
  library:     {type: double_stone_slab, variant: stone_brick}
  kitchen:     {type: double_wooden_slab, variant: oak}
  post office: {type: double_wooden_slab, variant: birch}
