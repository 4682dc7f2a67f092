"""Planning: recipe expansion, plan enumeration, scoring and ranking. Pure: no I/O.

``plan_session(levels, task, recipes, possession, settings, seed)`` turns the predictions of
every construal level into ranked plans (:mod:`.planner`).
"""

from harness.planning.planner import DepthReport, Level, PlannerSettings, PlanningSession, plan_session
from harness.planning.plans import Plan, assignments, enumerate_plans
from harness.planning.ranking import PlanPool
from harness.planning.recipes import Recipes, expansion_depths
from harness.planning.scoring import ScoreRule

__all__ = ["DepthReport", "Level", "Plan", "PlannerSettings", "PlanningSession", "Recipes", "ScoreRule",
           "assignments", "enumerate_plans", "expansion_depths", "plan_session", "PlanPool"]
