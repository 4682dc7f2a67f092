# Where a plan run's mission ends: after its search the agent walks to the nearest of these
# markers and Malmo's AgentQuitFromReachingPosition stops the mission when the agent's feet are
# within `tolerance` blocks (3-D distance, so y counts) of one. The nine points, y and tolerance
# are the authors' (chrismcclurg/CLT-Planning, models/malmo.py: get_missionXML's <Marker>s and
# run()'s get_endpoint options).
tolerance: 5
y: 4
points:   # (x, z), in the authors' order
  - [0, 620]
  - [0, 710]
  - [50, 595]
  - [50, 790]
  - [120, 595]
  - [190, 595]
  - [200, 790]
  - [220, 635]
  - [220, 710]
