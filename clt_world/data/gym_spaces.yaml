# How a mission's AgentHandlers become a Gymnasium env's spaces (harness/gym; the mapping is
# described in the README's "A Gymnasium environment" section). Verbs and keys are Malmo 0.37's
# (../shared/malmo/REFERENCE.md sections 1 and 5, Schemas/MissionHandlers.xsd).

# The verbs each command handler takes, lower-cased as Malmo compares them. A command goes to the
# first handler of the mission, in AgentHandlers order, that takes its verb and whose allow- or
# deny-list lets it through; the action space offers a command only where it would be carried out.
verbs:
  ContinuousMovementCommands: [move, strafe, pitch, turn, jump, crouch, attack, use]
  DiscreteMovementCommands: [move, jumpmove, strafe, jumpstrafe, turn, movenorth, moveeast, movesouth,
                             movewest, jumpnorth, jumpeast, jumpsouth, jumpwest, jump, look, attack, use, jumpuse]
  AbsoluteMovementCommands: [tp, tpx, tpy, tpz, setyaw, setpitch]
  InventoryCommands: [swapinventoryitems, combineinventoryitems, discardcurrentitem, hotbar.1, hotbar.2,
                      hotbar.3, hotbar.4, hotbar.5, hotbar.6, hotbar.7, hotbar.8, hotbar.9]
  ChatCommands: [chat]
  MissionQuitCommands: [quit]
  SimpleCraftCommands: [craft]
  NearbyCraftCommands: [craftnearby]
  NearbySmeltCommands: [smeltnearby]
  PlaceCommands: [place]

# ContinuousMovementCommands as a Box: one coordinate per verb, in this order. An analog verb is
# sent as "verb v" (v in [-1, 1]); a toggle verb as "verb 1" while its coordinate is > 0 and
# "verb 0" otherwise. A command is sent only when it differs from the last one sent for its verb
# (Malmo holds a continuous command until the next one; every "turn" resets its wall-clock timer).
continuous:
  analog: [move, strafe, pitch, turn]
  toggle: [jump, crouch, attack, use]

# The handlers with a fixed set of argument-free commands: one Discrete index per command (index
# 0 sends nothing), over the mission's handlers in AgentHandlers order. A command of several lines
# is sent as one step. Commands that need coordinates, slots, text or an item (tp, swapInventoryItems,
# chat, craft...) are not in the default space, nor is MissionQuitCommands' quit (an agent that
# quits ends its own episode): name them in the env's `actions` list instead.
discrete:
  DiscreteMovementCommands: ["move 1", "move -1", "strafe 1", "strafe -1", "turn 1", "turn -1",
                             "movenorth 1", "moveeast 1", "movesouth 1", "movewest 1",
                             "jumpmove 1", "jumpmove -1", "jumpstrafe 1", "jumpstrafe -1",
                             "jumpnorth 1", "jumpeast 1", "jumpsouth 1", "jumpwest 1",
                             "jump 1", "look 1", "look -1", "attack 1", "use 1", "jumpuse 1"]
  InventoryCommands: ["hotbar.1 1\nhotbar.1 0", "hotbar.2 1\nhotbar.2 0", "hotbar.3 1\nhotbar.3 0",
                      "hotbar.4 1\nhotbar.4 0", "hotbar.5 1\nhotbar.5 0", "hotbar.6 1\nhotbar.6 0",
                      "hotbar.7 1\nhotbar.7 0", "hotbar.8 1\nhotbar.8 0", "hotbar.9 1\nhotbar.9 0"]

# ObservationFromFullStats as the "stats" vector, in this order (Name, a string, is left out;
# IsAlive is 1 or 0), each with the range Minecraft keeps it in: the world's 30 million blocks,
# the server's yaw (yaw % 360, so within (-360, 360)) and pitch, the largest max-health
# attribute, food 0-20, air down to -20 while drowning; counters up to Java's int or long range.
# (A value beyond its range would be clipped to it.)
full_stats:
  - [XPos, -30000000, 30000000]
  - [YPos, -30000000, 30000000]
  - [ZPos, -30000000, 30000000]
  - [Yaw, -360, 360]
  - [Pitch, -90, 90]
  - [Life, 0, 1024]
  - [Food, 0, 20]
  - [Air, -20, 300]
  - [XP, 0, 2147483647]
  - [Score, -2147483648, 2147483647]
  - [IsAlive, 0, 1]
  - [DistanceTravelled, 0, 2147483647]
  - [TimeAlive, 0, 2147483647]
  - [MobsKilled, 0, 2147483647]
  - [PlayersKilled, 0, 2147483647]
  - [DamageTaken, 0, 2147483647]
  - [DamageDealt, 0, 2147483647]
  - [WorldTime, 0, 9.2233720368547758e18]
  - [TotalTime, 0, 9.2233720368547758e18]

# ObservationFromFullInventory: the player's inventory slots (0-8 hotbar, 9-35 main, 36-39 armour,
# 40 off-hand) and the largest stack a slot holds.
inventory_slots: 41
max_stack: 64

# Where a mission asks Malmo for randomness, which reset(seed=s) pins to s: an attribute of an
# element when it is missing or blank ("leave blank to get a random world"), and the text of
# an element when it is "random".
seeds:
  attributes: {FlatWorldGenerator: seed, DefaultWorldGenerator: seed, ClassroomDecorator: seed}
  random_text: [MazeDecorator/Seed, MazeDecorator/MaterialSeed, SnakeDecorator/Seed,
                SnakeDecorator/MaterialSeed, MovingTargetDecorator/Seed]

# Names in grids, inventories and NearbyEntities ranges become Minecraft 1.11.2's numeric ids
# (minecraft-data: blocks 0-255, items 256 and up, a block's item sharing its id); an entity that
# is not an item is entity_offset + its entity id, matched by its name lower-cased without
# underscores, or through these aliases of Malmo's legacy names (Schemas/Types.xsd EntityTypes).
# A name none of them knows (another player, a custom name tag) is -1.
entity_offset: 4096
entity_aliases: {PigZombie: zombie_pigman, LavaSlime: magma_cube, WitherBoss: wither, MushroomCow: mooshroom,
                 Ozelot: ocelot}
