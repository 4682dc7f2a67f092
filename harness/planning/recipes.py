"""Recipe expansion: which items would do instead of the task item, depth by depth.

Depth 0 needs the task item itself. Depth d+1 needs the ingredients of every depth-d item that
has a recipe, plus the depth-d items that have none (they must be found as they are). When no
depth-d item has a recipe there is no depth d+1. Counts do not matter: one sighting of an
ingredient is enough (as in the authors' planner, whose recipe matrix is thresholded at > 0).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

from clt_world.items import ItemTable


@dataclass(frozen=True)
class Recipes:
    """``ingredients[item]``: the display names an item is made from (absent: no recipe);
    ``order[item]``: its truth.xlsx row, so every item list comes out in one fixed order."""

    ingredients: Mapping[str, tuple[str, ...]]
    order: Mapping[str, int]

    @classmethod
    def from_items(cls, items: ItemTable) -> Recipes:
        ingredients = {it.name: tuple(dict.fromkeys(name for name, _ in it.ingredients))
                       for it in items.items_in_order if it.ingredients}
        order = {it.name: it.index for it in items.items_in_order}
        return cls(MappingProxyType(ingredients), MappingProxyType(order))

    @classmethod
    def from_mapping(cls, ingredients: Mapping[str, Sequence[str]], items: Sequence[str]) -> Recipes:
        """Hand-made recipes over ``items`` (in that order), for small worlds in tests and notebooks."""
        order = {name: i for i, name in enumerate(items)}
        unknown = sorted({n for k, v in ingredients.items() for n in (k, *v)} - set(order))
        if unknown:
            raise KeyError(f"recipes name items that are not listed: {', '.join(unknown)}")
        return cls(MappingProxyType({k: tuple(dict.fromkeys(v)) for k, v in ingredients.items() if v}),
                   MappingProxyType(order))

    def has_recipe(self, item: str) -> bool:
        return item in self.ingredients

    def sorted(self, items: Iterable[str]) -> tuple[str, ...]:
        """Distinct items in table order."""
        return tuple(sorted(set(items), key=self.order.__getitem__))

    def expand(self, items: Iterable[str], keep: frozenset[str] = frozenset()) -> tuple[str, ...] | None:
        """The next depth: ingredients of the items with a recipe, the others (and ``keep``) as they
        are; None when no item outside ``keep`` has a recipe (the expansion ends)."""
        items = tuple(items)
        if not any(self.has_recipe(i) for i in items if i not in keep):
            return None
        out: list[str] = []
        for item in items:
            out.extend(self.ingredients[item] if self.has_recipe(item) and item not in keep else (item,))
        return self.sorted(out)


def expansion_depths(recipes: Recipes, task: str, max_expansions: int,
                     keep: frozenset[str] = frozenset()) -> tuple[tuple[str, ...], ...]:
    """The items needed at depths 0..``max_expansions`` (fewer when the recipes run out).

    ``keep``: items not expanded further (those already in possession need no ingredients).
    """
    depths = [(task,)]
    while len(depths) <= max_expansions:
        nxt = recipes.expand(depths[-1], keep)
        if nxt is None:
            break
        depths.append(nxt)
    return tuple(depths)
