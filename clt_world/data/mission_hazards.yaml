# Malmo types that a mission never draws, because in the game they trap the agent, kill it, or
# wreck the town around them (or, for air, because drawing it draws nothing). Items of truth.xlsx with one of these types are left out of every
# mission (as are the types Malmo's schema rejects; see clt_world.malmo_types).
#
# `authors: true` marks the authors' own problemList (models/malmo.py, get_missionXML: "problematic
# items (agent gets stuck)"). Their get_DrawBlock skipped those without drawing a position, so the
# authors' placement scheme (mission.placement: one_per_type) skips them without a random draw too;
# the others we added, and that scheme still makes their draws (as the authors' code did) but
# does not draw them.
hazards:
  - {type: water, authors: true, reason: "flows over the ground around it; the agent swims and drifts"}
  - {type: lava, authors: true, reason: "flows and sets fire to what burns; the agent is slowed and set alight"}
  - {type: web, authors: true, reason: "cobweb: an agent that walks into it is held almost still"}
  - {type: white_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: orange_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: magenta_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: light_blue_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: yellow_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: lime_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: pink_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: gray_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: silver_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: cyan_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: purple_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: blue_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: brown_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: green_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: red_shulker_box, authors: true, reason: "shulker box: on the authors' list of blocks the agent gets stuck on"}
  - {type: black_shulker_box, authors: false, reason: "the sixteenth shulker box: the authors' list names gray twice and misses black"}
  - {type: ice, authors: false, reason: "melts into a water source block, which then flows, when a light source (torch, glowstone, sea lantern, jack o'lantern) is drawn near it"}
  - {type: tnt, authors: false, reason: "explodes when powered (a redstone block or torch beside it, a pressure plate the agent steps on, a daylight detector at noon), destroying the items and walls around it"}
  - {type: piston, authors: false, reason: "pushes the blocks and items beside it when powered (an item on a wooden pressure plate, a daylight detector at noon, a redstone block beside it), rearranging the location"}
  - {type: sticky_piston, authors: false, reason: "pushes and pulls the blocks beside it when powered, as a piston does"}
  - {type: air, authors: false, reason: "draws nothing: air is where no block is (the agent sees it in every block_obs all the same)"}
