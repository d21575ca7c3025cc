# Voilà configuration of the Playground app (`make app`; Voilà 0.5, see requirements.txt).
# `make app` runs: JUPYTER_PATH=app voila book/playground.ipynb --Voila.config_file_paths=app
from walklib.widgets.app import prelaunch_hook

c = get_config()  # noqa: F821  (provided by traitlets when it loads this file)

# Only on this machine, and no browser opened: the command prints the address to open.
c.Voila.ip = "127.0.0.1"
c.Voila.open_browser = False
# A busy port is an error (not a silent move to another port): choose one with APP_PORT=...
c.Voila.port_retries = 0

# Run and show only the cells tagged "app" (no MyST narrative, no exercises).
c.VoilaConfiguration.prelaunch_hook = prelaunch_hook

# Load only the Lab extensions the explorers need: Voilà's widget manager for ipywidgets 8 and
# the widgets' own extension. Every other installed Lab extension is denied (the preview
# extension, jupyterlab_pygments, and those of JupyterLab, Notebook or nbgrader when installed):
# Voilà has no server side for them, and their failed requests fill the browser console.
c.VoilaConfiguration.extension_allowlist = ["@voila-dashboards/widgets-manager8",
                                            "@jupyter-widgets/jupyterlab-manager"]

# Voilà's lab template, without its style sheets from a CDN (app/voila/templates/playground).
c.VoilaConfiguration.template = "playground"
