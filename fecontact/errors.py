"""The two kinds of failure a user sees: bad input and a model that cannot be solved."""


class InputError(ValueError):
    """Invalid user input: names the offending field and what is allowed.

    ``str(err)`` is a single line, ``"<field>: <problem>"``, suitable for the CLI.
    """

    def __init__(self, field: str, problem: str):
        self.field = field
        self.problem = problem
        super().__init__(f"{field}: {problem}")


class SolverError(RuntimeError):
    """The model has no solution for the request (or the solver could not find it).

    ``where`` says where (e.g. the abduction angle), ``partial`` may hold whatever was
    computed before the failure (converged steps are never thrown away).
    """

    def __init__(self, message: str, where: str | None = None, partial=None):
        self.where = where
        self.partial = partial
        super().__init__(f"{where}: {message}" if where else message)
