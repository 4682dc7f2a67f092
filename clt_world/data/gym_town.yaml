# CLT-Town (harness/gym/town.py): a trial's town mission (mission_xml.build_mission, the map and
# seed of the episode) with a task for a reinforcement learner: reach where the task item lies.
# Malmo's own producers give the reward and end the episode, so a real client does the same.
#
# RewardForReachingPosition: `reward` once, when the agent's feet come within `tolerance` blocks
# (3-D) of the ground cell under the task item (each place it is drawn), and the approach
# rewards once each, on the way there, as the agent first comes within their distance of it.
# AgentQuitFromReachingPosition ends the mission at the item (`description`), besides the
# town's exits.
reward: 100
tolerance: 1.5
description: task_item_reached
approach:
  - {tolerance: 32, reward: 5}
  - {tolerance: 16, reward: 10}
  - {tolerance: 8, reward: 20}
