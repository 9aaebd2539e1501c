# The documentation site: the guides in docs/ and an API reference generated from the
# docstrings (mkdocstrings). `pip install ".[docs]" && mkdocs build --strict` writes site/;
# `mkdocs serve` previews it on 127.0.0.1:8000.
site_name: pts
site_description: Phase transfer sequences for humanoid learning from demonstration
docs_dir: docs
site_dir: site
strict: true
theme:
  name: readthedocs
  navigation_depth: 3

nav:
  - Home: index.md
  - Guides:
      - The API: api.md
      - Recordings and formats: recordings.md
      - Change points (pts.detect): detect.md
      - PTS variants: variants.md
      - Evaluating representations: evaluation.md
      - The simulated iCub: sim.md
      - Experiments: experiments.md
      - Roll and rise: rar.md
      - Distributed runs: distributed.md
      - Speed: speed.md
      - The RSST definition: rsst.md
      - Architecture: architecture.md
  - API reference:
      - pts: reference/pts.md
      - pts.io: reference/io.md
      - pts.presets and pts.variants: reference/presets.md
      - pts.evaluation: reference/evaluation.md
      - Batch work, ranking, tuning, plots: reference/tools.md
      - pts.sim: reference/sim.md
      - pts.learn: reference/learn.md
      - pts.execution: reference/execution.md

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: google
            # A docstring documents options passed as **options (pts.rsst's RSST options) and
            # pairs of parameters on one line ("a, b:"); griffe cannot match those to the
            # signature. Every other griffe warning fails the strict build.
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: false
            heading_level: 2

markdown_extensions:
  - toc:
      permalink: true
  - admonition
  - tables
  - fenced_code

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
