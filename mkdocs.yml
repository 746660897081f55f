site_name: granflow
site_description: Dense granular chute flows from DEM to continuum fields, closures and solutions
repo_name: granflow
docs_dir: docs
strict: true
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Science: science.md
  - File formats: formats.md
  - HPC and pipelines: hpc.md
  - Validation: validation.md
  - Python API: api.md
  - Contributing: contributing.md
theme:
  name: mkdocs
markdown_extensions:
  - toc:
      permalink: true
  - admonition
  - tables
  - fenced_code
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            heading_level: 3
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
