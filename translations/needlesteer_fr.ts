<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="fr_FR">
<context>
    <name>needlesteer::ui::MainWindow</name>
    <message>
        <source>&amp;About NeedleSteer</source>
        <translation>À &amp;propos de NeedleSteer</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Fichier</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>&amp;Aide</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Quitter</translation>
    </message>
    <message>
        <source>&amp;Reset camera</source>
        <translation>&amp;Réinitialiser la caméra</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Affichage</translation>
    </message>
    <message>
        <source>About NeedleSteer</source>
        <translation>À propos de NeedleSteer</translation>
    </message>
    <message>
        <source>Ctrl+D</source>
        <translation>Ctrl+D</translation>
    </message>
    <message>
        <source>Demo case: foam 120 × 60 × 10 mm, 21-gauge needle 120 mm.</source>
        <translation>Cas de démonstration : mousse 120 × 60 × 10 mm, aiguille 21 G de 120 mm.</translation>
    </message>
    <message>
        <source>Main</source>
        <translation>Principale</translation>
    </message>
    <message>
        <source>NeedleSteer</source>
        <translation>NeedleSteer</translation>
    </message>
    <message>
        <source>Open &amp;demo case</source>
        <translation>Ouvrir le cas de &amp;démonstration</translation>
    </message>
    <message>
        <source>Open the built-in demo: the paper's foam block and 21-gauge needle</source>
        <translation>Ouvrir la démonstration intégrée : le bloc de mousse et l'aiguille 21 G de l'article</translation>
    </message>
    <message>
        <source>Ready. File → Open demo case shows the paper's foam block and needle.</source>
        <translation>Prêt. Fichier → Ouvrir le cas de démonstration affiche le bloc de mousse et l'aiguille de l'article.</translation>
    </message>
    <message>
        <source>Show the whole scene</source>
        <translation>Afficher toute la scène</translation>
    </message>
    <message>
        <source>&lt;h3&gt;NeedleSteer %1&lt;/h3&gt;&lt;p&gt;Planning and guidance of robotic flexible-needle insertion into deformable structures, driven by an inverse finite-element simulation.&lt;/p&gt;&lt;p&gt;Licensed under the GNU General Public License, version 3 or later.&lt;/p&gt;&lt;p&gt;Built with:&lt;/p&gt;&lt;ul&gt;%2&lt;/ul&gt;</source>
        <translation>&lt;h3&gt;NeedleSteer %1&lt;/h3&gt;&lt;p&gt;Planification et guidage de l'insertion robotisée d'une aiguille flexible dans des structures déformables, pilotés par une simulation inverse par éléments finis.&lt;/p&gt;&lt;p&gt;Distribué sous la licence publique générale GNU, version 3 ou ultérieure.&lt;/p&gt;&lt;p&gt;Construit avec :&lt;/p&gt;&lt;ul&gt;%2&lt;/ul&gt;</translation>
    </message>
</context>
</TS>
