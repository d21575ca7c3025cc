"""The book's Sphinx extension: offline JavaScript with a one-line fallback, buttons from one setting."""
from __future__ import annotations

import logging
from types import SimpleNamespace

import pytest

from scripts import load_script

offline_assets = load_script("book/_ext/offline_assets.py")


def fake_app(tmp_path):
    return SimpleNamespace(confdir=str(tmp_path))


def config():
    return SimpleNamespace(mathjax_path="https://cdn.example/mathjax.js", nb_ipywidgets_js={},
                           html_theme_options={"repository_url": ""})


def test_without_npm_the_build_says_so_in_one_line_and_keeps_the_cdn(tmp_path, monkeypatch, caplog):
    monkeypatch.setattr(offline_assets.shutil, "which", lambda name: None)
    conf = config()
    with caplog.at_level(logging.INFO):
        offline_assets._prepare_assets(fake_app(tmp_path), conf)
    lines = [r.getMessage() for r in caplog.records if "offline assets" in r.getMessage()]
    assert len(lines) == 1, lines
    assert "npm not found" in lines[0] and "CDN" in lines[0]
    for name in offline_assets.ASSETS:
        assert name in lines[0]
    assert conf.mathjax_path == "https://cdn.example/mathjax.js"       # untouched: the CDN
    assert all("://" in url for url in conf.nb_ipywidgets_js if "vendor/widgets_setup" not in url)


def test_a_fetched_asset_is_served_from_the_site(tmp_path, monkeypatch):
    """With the packages in the cache (as npm pack leaves them), pages load them from vendor/."""
    monkeypatch.setattr(offline_assets.shutil, "which", lambda name: None)  # no npm needed
    cache = tmp_path / "_build" / ".assets"
    for asset in offline_assets.ASSETS.values():
        folder = cache / asset.spec.replace("/", "+") / asset.folder
        folder.mkdir(parents=True)
        (folder / asset.entry).write_text("// stub")
    conf = config()
    offline_assets._prepare_assets(fake_app(tmp_path), conf)
    assert conf.mathjax_path == "../vendor/mathjax/tex-mml-chtml.js"
    assert all("://" not in url for url in conf.nb_ipywidgets_js)


def test_npm_failure_is_one_reason_not_a_traceback(tmp_path, monkeypatch):
    monkeypatch.setattr(offline_assets.shutil, "which", lambda name: "/bin/false")
    with pytest.raises(offline_assets.Unavailable, match="npm could not fetch mathjax@"):
        offline_assets.fetch(offline_assets.ASSETS["mathjax"], tmp_path)


@pytest.mark.parametrize("url", ["", "https://github.com/someone/walking-book"])
def test_launch_and_repository_buttons_follow_the_repository_url(url):
    conf = config()
    conf.html_theme_options["repository_url"] = url
    offline_assets._configure_buttons(None, conf)
    options = conf.html_theme_options
    if url:
        assert options["launch_buttons"]["binderhub_url"] == "https://mybinder.org"
        assert options["launch_buttons"]["colab_url"] == "https://colab.research.google.com"
        assert options["use_repository_button"] and options["use_issues_button"]
    else:
        assert options["launch_buttons"] == {}
        assert not options["use_repository_button"] and not options["use_issues_button"]
