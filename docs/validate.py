"""Regenerate the validation report ``docs/validation.md`` and its six figures.

The entry point of ``make validate``: the cases, figures and report are the package
``docs/validation/`` (see its docstring), found beside this script (a script's folder
heads ``sys.path``), with the independent references of ``tests/references/``::

    PYTHONPATH=tests python docs/validate.py [--out FOLDER] [--quick]
"""

from validation.run import main

if __name__ == "__main__":
    main()
