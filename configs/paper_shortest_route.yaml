# The authors' code, but each plan's locations visited in the shortest order (A* walking
# distance) instead of their fixed clockwise order.
extends: paper.yaml
name: paper-shortest-route

agent:
  route: shortest
