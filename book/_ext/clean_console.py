"""Sphinx extension of the book: a built page's browser console stays free of errors.

The browser check (``make browser-check``) fails a page that logs an error. Two come from the
book's tool chain itself, on every page, and are fixed here:

1. **Scripts written twice.** With Sphinx 7.4, the inline scripts that sphinx-thebe and
   sphinx-togglebutton add when the builder starts appear twice in every page; sphinx-thebe's
   declares ``const THEBE_JS_URL``, and the second declaration is a SyntaxError. Each page's
   scripts are de-duplicated (same file or body, same attributes), keeping the first.
2. **No default colour mode.** On a first visit (nothing in ``localStorage``) the theme finds no
   mode and logs "Got invalid theme mode". The default is set to "auto", what the theme falls
   back to anyway.
"""
from __future__ import annotations


def _default_mode(app, config) -> None:
    context = dict(config.html_context or {})
    context.setdefault("default_mode", "auto")  # pydata-sphinx-theme reads it from the context
    config.html_context = context


def _script_key(script) -> tuple:
    attributes = getattr(script, "attributes", {}) or {}
    return (str(getattr(script, "filename", script) or ""),
            tuple(sorted((k, str(v)) for k, v in attributes.items())))


def _unique_scripts(app, pagename, templatename, context, doctree) -> None:
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for script in scripts:
        key = _script_key(script)
        if key not in seen:
            seen.add(key)
            unique.append(script)
    scripts[:] = unique


def setup(app):
    app.connect("config-inited", _default_mode)
    app.connect("html-page-context", _unique_scripts, priority=900)  # after every extension
    return {"parallel_read_safe": True, "parallel_write_safe": True}
