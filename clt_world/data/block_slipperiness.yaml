# How slippery a block is to walk on, in Minecraft 1.11.2 (Block.slipperiness): what the game's
# collision shapes (minecraft-data) do not carry. A walking body's friction is 0.91 x this, and its
# acceleration 0.1 x 0.16277136 / friction^3 (../shared/minecraft/PHYSICS.md, section 1).
default: 0.6
blocks:
  ice: 0.98
  packed_ice: 0.98
  frosted_ice: 0.98
  slime: 0.8
