# The authors' fixed clockwise order around the town (models/malmo.py, get_route): a plan's
# locations are visited in this order, rotated to start at the entrance nearest the agent.
clockwise:
  - church
  - restaurant
  - store
  - hospital
  - library
  - museum
  - farm
  - landfill
  - lake
  - bedroom
  - kitchen
  - gas station
  - house
  - school
  - post office
  - office
  - garden
  - brewery
