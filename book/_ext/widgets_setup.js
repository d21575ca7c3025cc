// Set-up of the Jupyter widgets' HTML manager on the book's pages (loaded after RequireJS and
// before the manager's embed-amd.js, only on pages with widgets; see offline_assets.py).
//
// 1. The manager loads its fonts relative to the RequireJS URL of its own module, by default
//    the page's folder. With `data-html-manager` (the manager's folder, relative to this
//    script), the module is mapped to the copy served with the site, so the fonts come from
//    there too.
// 2. The manager typesets widget labels with the MathJax 2 API (MathJax.Hub.Queue); the book
//    loads MathJax 3, which has no Hub. Without this, every label throws a TypeError. The shim
//    hands the element to MathJax 3's typesetPromise.
(function () {
  "use strict";
  var script = document.currentScript;
  var manager = script && script.getAttribute("data-html-manager");
  if (manager && window.require && window.require.config) {
    var folder = new URL(manager, script.src).href.replace(/\/$/, "");
    window.require.config({ paths: { "@jupyter-widgets/html-manager/dist": folder } });
  }

  function shimMathJax2() {
    var mathjax = window.MathJax;
    if (!mathjax || mathjax.Hub) {
      return;
    }
    mathjax.Hub = {
      Queue: function (job) {
        var element = job && job[2];
        if (element && typeof mathjax.typesetPromise === "function") {
          mathjax.typesetPromise([element]).catch(function () {});
        }
      },
    };
  }
  shimMathJax2();
  // MathJax 3 is loaded with `defer`: it replaces window.MathJax before DOMContentLoaded, and
  // the manager renders the widgets on `load`.
  document.addEventListener("DOMContentLoaded", shimMathJax2);
  window.addEventListener("load", shimMathJax2, true);
})();
