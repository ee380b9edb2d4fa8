# Optional local hooks for those who use pre-commit (https://pre-commit.com): the checks .ci/run makes first.
# pre-commit install; pre-commit run --all-files
repos:
  - repo: local
    hooks:
      - id: clang-format
        name: clang-format (.clang-format, clang-format 14)
        entry: clang-format --dry-run -Werror --style=file
        language: system
        types_or: [c++, c]
      - id: make-maps-check
        name: generated maps are current (scripts/make_maps.py --check)
        entry: /usr/bin/python3 scripts/make_maps.py --check
        language: system
        files: ^(scripts/make_maps\.py|scripts/oc_maps/|maps/|test/data/)
        pass_filenames: false
      - id: check-sizes
        name: no file of src/ over 500 lines, no function over 120 (scripts/check_sizes.py)
        entry: /usr/bin/python3 scripts/check_sizes.py
        language: system
        files: ^src/
        pass_filenames: false
