"""Task registry: TASKS maps names to task classes, make_task builds one from keyword arguments."""

from dataclasses import fields

from pam_gym.tasks.base import Task
from pam_gym.tasks.circle import CircleTask
from pam_gym.tasks.paper_line import PaperLineTask
from pam_gym.tasks.random_smooth import RandomSmoothTask
from pam_gym.tasks.reach import ReachTask

TASKS: dict[str, type[Task]] = {cls.name: cls for cls in (PaperLineTask, ReachTask, CircleTask, RandomSmoothTask)}


def make_task(name: str, **kwargs) -> Task:
    """Build the task ``name`` with ``kwargs``.

    Raises:
        ValueError: unknown name (lists TASKS), unknown kwarg (lists the task's kwargs), or an invalid
            kwarg value (names the kwarg).
    """
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; valid tasks: {sorted(TASKS)}")
    cls = TASKS[name]
    valid = [f.name for f in fields(cls)]
    unknown = sorted(set(kwargs) - set(valid))
    if unknown:
        raise ValueError(f"unknown kwarg(s) {unknown} for task {name!r}; valid kwargs: {valid}")
    return cls(**kwargs)
