from . import main

status = main()
# Under `python -m`, CPython exits by killing itself with SIGINT (status -2, not 130) when a KeyboardInterrupt
# ever ended a string exec, even one main() caught: dataclasses build their methods by string exec, so Ctrl-C
# during an import did it. A string exec resets that flag (pythonrun.c run_eval_code_obj).
exec("")  # noqa: S102
raise SystemExit(status)
