# The singletrack documentation site: `make docs` builds it offline into site/.
# Nothing here fetches from the network: no web fonts (font: false), no social cards, no
# privacy plugin, no external object inventories.
site_name: singletrack
site_description: Handling of single-track vehicles (bicycles and motorcycles)
docs_dir: docs
site_dir: site
use_directory_urls: false   # pages as name.html, so the site works opened from disk
strict: true
theme:
  name: material
  font: false
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: blue grey
plugins:
  - search    # served over http its worker searches; opened from disk the pages still read
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            docstring_options:
              warn_missing_types: false
              warn_unknown_params: false
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
markdown_extensions:
  - attr_list
  - def_list
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Install: install.md
  - Conventions: conventions.md
  - Models and results: models.md
  - Tutorials:
      - Vehicles: vehicles.md
      - Linear benchmark model: linear.md
      - Balance of rear-steered bicycles: balance.md
      - Steady turning, simple model: steady.md
      - Instrumented-bicycle trials: trials.md
      - The trial format: trial-format.md
      - Cornering trim and torque decomposition: trim.md
      - Master steering curves: master.md
      - Tyres: tyres.md
      - Motorcycles: motorcycles.md
      - Nonlinear dynamics and simulation: dynamics.md
      - Design-space sweeps: sweep.md
      - The explorer: explore.md
      - Reproduction table: reproduction.md
  - Command line: cli.md
  - API reference:
      - Overview: api/index.md
      - Vehicles: api/vehicles.md
      - Tyres: api/tyres.md
      - Linear model: api/linear.md
      - Balance: api/balance.md
      - Steady turning and trim: api/steady.md
      - Trials: api/trials.md
      - Dynamics: api/dynamics.md
      - Sweeps: api/sweep.md
      - Reproduction: api/reproduce.md
      - Errors: api/errors.md
  - Reproduction notes: reproduction-notes.md
  - References: references.md
