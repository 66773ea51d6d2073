"""The two kinds of failure every module raises, and what the CLI makes of them.

``BadInput``: the user's files or options are wrong (a scenario key, an FMU that does
not fit, a map, a suite); nothing ran. One line naming the file, key or variable and
what was expected. Exit code 2.
``RunFailure``: the input was good but the run failed (an FMU error, a worker that
died); what was computed until then is kept. Exit code 1.
"""


class BadInput(ValueError):
    exit_code = 2


class ScenarioError(BadInput):
    """A file the user gave (a scenario, a campaign, a map, ...) is wrong: the message names
    the file, the line where it is known, the key, and what was expected."""


class RunFailure(RuntimeError):
    exit_code = 1


class CampaignError(BadInput):
    """A campaign file, or a list of scenarios, that is wrong (exit code 2)."""
