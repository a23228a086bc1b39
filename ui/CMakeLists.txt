# opensf_ui (panels and GL helpers, depends on opensf_core) arrives with the
# workbench; until then this folder only holds its place in the layout.
