from ._nepso import TestFunction as TestFunction

def names() -> list[str]: ...
def by_name(name: str) -> TestFunction: ...

rosenbrock_paper: TestFunction
sphere: TestFunction
griewank_paper: TestFunction
rastrigin: TestFunction
griewank: TestFunction
griewank_4000_paper_box: TestFunction
rosenbrock: TestFunction
ackley: TestFunction
schwefel: TestFunction
