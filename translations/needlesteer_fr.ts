<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="fr_FR">
<context>
    <name>main</name>
    <message>
        <source>Planning and guidance of robotic flexible-needle insertion.</source>
        <translation>Planification et guidage de l&apos;insertion robotisée d&apos;une aiguille flexible.</translation>
    </message>
    <message>
        <source>Open the demo case at start: the phantom imported, segmented, meshed and planned.</source>
        <translation>Ouvrir le cas de démonstration au démarrage : le fantôme importé, segmenté, maillé et planifié.</translation>
    </message>
    <message>
        <source>Render the window, save it as PNG to &lt;file&gt; and quit.</source>
        <translation>Afficher la fenêtre, l&apos;enregistrer en PNG dans &lt;file&gt; et quitter.</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::ImportPanel</name>
    <message>
        <source>Open the demo phantom</source>
        <translation>Ouvrir le fantôme de démonstration</translation>
    </message>
    <message>
        <source>Generate the synthetic CT of the paper&apos;s foam block, thread and markers</source>
        <translation>Générer le scanner synthétique du bloc de mousse, du fil et des marqueurs de l&apos;article</translation>
    </message>
    <message>
        <source>Open image file…</source>
        <translation>Ouvrir un fichier image…</translation>
    </message>
    <message>
        <source>NRRD, MetaImage, NIfTI or a single DICOM file</source>
        <translation>NRRD, MetaImage, NIfTI ou un fichier DICOM seul</translation>
    </message>
    <message>
        <source>Open DICOM folder…</source>
        <translation>Ouvrir un dossier DICOM…</translation>
    </message>
    <message>
        <source>List the DICOM series of a folder and choose one</source>
        <translation>Lister les séries DICOM d&apos;un dossier et en choisir une</translation>
    </message>
    <message>
        <source>Patient</source>
        <translation>Patient</translation>
    </message>
    <message>
        <source>Study</source>
        <translation>Étude</translation>
    </message>
    <message>
        <source>Series</source>
        <translation>Série</translation>
    </message>
    <message>
        <source>Description</source>
        <translation>Description</translation>
    </message>
    <message>
        <source>Slices</source>
        <translation>Coupes</translation>
    </message>
    <message>
        <source>DICOM series in the folder:</source>
        <translation>Séries DICOM du dossier :</translation>
    </message>
    <message>
        <source>Import the selected series</source>
        <translation>Importer la série sélectionnée</translation>
    </message>
    <message>
        <source>Select a series in the table first</source>
        <translation>Sélectionnez d&apos;abord une série dans le tableau</translation>
    </message>
    <message>
        <source>Import this series as the case&apos;s image</source>
        <translation>Importer cette série comme image du cas</translation>
    </message>
</context>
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
        <source>Show the whole scene</source>
        <translation>Afficher toute la scène</translation>
    </message>
    <message>
        <source>&lt;h3&gt;NeedleSteer %1&lt;/h3&gt;&lt;p&gt;Planning and guidance of robotic flexible-needle insertion into deformable structures, driven by an inverse finite-element simulation.&lt;/p&gt;&lt;p&gt;Licensed under the GNU General Public License, version 3 or later.&lt;/p&gt;&lt;p&gt;Built with:&lt;/p&gt;&lt;ul&gt;%2&lt;/ul&gt;</source>
        <translation>&lt;h3&gt;NeedleSteer %1&lt;/h3&gt;&lt;p&gt;Planification et guidage de l&apos;insertion robotisée d&apos;une aiguille flexible dans des structures déformables, pilotés par une simulation inverse par éléments finis.&lt;/p&gt;&lt;p&gt;Distribué sous la licence publique générale GNU, version 3 ou ultérieure.&lt;/p&gt;&lt;p&gt;Construit avec :&lt;/p&gt;&lt;ul&gt;%2&lt;/ul&gt;</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Annuler</translation>
    </message>
    <message>
        <source>Stop the running task (Esc)</source>
        <translation>Arrêter la tâche en cours (Échap)</translation>
    </message>
    <message>
        <source>%1: cancelled; nothing was changed.</source>
        <translation>%1 : annulé ; rien n’a été modifié.</translation>
    </message>
    <message>
        <source>The workflow: each step needs the one before</source>
        <translation>Le déroulement : chaque étape a besoin de la précédente</translation>
    </message>
    <message>
        <source>Axial</source>
        <translation>Axiale</translation>
    </message>
    <message>
        <source>Coronal</source>
        <translation>Coronale</translation>
    </message>
    <message>
        <source>Sagittal</source>
        <translation>Sagittale</translation>
    </message>
    <message>
        <source>3D</source>
        <translation>3D</translation>
    </message>
    <message>
        <source>Along the path</source>
        <translation>Le long du trajet</translation>
    </message>
    <message>
        <source>Needle&apos;s eye</source>
        <translation>Vue de l&apos;aiguille</translation>
    </message>
    <message>
        <source>This step comes with issue #7 (guidance with the robot and tracker; replay of recordings).</source>
        <translation>Cette étape arrive avec le ticket n° 7 (guidage avec le robot et le localisateur ; relecture des enregistrements).</translation>
    </message>
    <message>
        <source>Placement: click in a slice or on the foam in 3D to add a point; drag a point in a slice to move it.</source>
        <translation>Placement : cliquez dans une coupe ou sur la mousse en 3D pour ajouter un point ; faites glisser un point dans une coupe pour le déplacer.</translation>
    </message>
    <message>
        <source>Placement off: clicks move the cursor.</source>
        <translation>Placement désactivé : les clics déplacent le curseur.</translation>
    </message>
    <message>
        <source>Clear the trajectory</source>
        <translation>Effacer la trajectoire</translation>
    </message>
    <message>
        <source>Open the built-in demo: the phantom of the paper&apos;s foam block, imported, segmented, meshed and planned along its thread</source>
        <translation>Ouvrir la démonstration intégrée : le fantôme du bloc de mousse de l&apos;article, importé, segmenté, maillé et planifié le long de son fil</translation>
    </message>
    <message>
        <source>Open &amp;image…</source>
        <translation>Ouvrir une &amp;image…</translation>
    </message>
    <message>
        <source>Ctrl+I</source>
        <translation>Ctrl+I</translation>
    </message>
    <message>
        <source>Import a CT: NRRD, MetaImage, NIfTI or DICOM file</source>
        <translation>Importer un scanner : fichier NRRD, MetaImage, NIfTI ou DICOM</translation>
    </message>
    <message>
        <source>Open DICOM &amp;folder…</source>
        <translation>Ouvrir un &amp;dossier DICOM…</translation>
    </message>
    <message>
        <source>Ctrl+Shift+I</source>
        <translation>Ctrl+Shift+I</translation>
    </message>
    <message>
        <source>List the DICOM series of a folder</source>
        <translation>Lister les séries DICOM d&apos;un dossier</translation>
    </message>
    <message>
        <source>&amp;Open case…</source>
        <translation>&amp;Ouvrir un cas…</translation>
    </message>
    <message>
        <source>Open a saved plan (a .nscase folder)</source>
        <translation>Ouvrir un plan enregistré (un dossier .nscase)</translation>
    </message>
    <message>
        <source>&amp;Save case</source>
        <translation>&amp;Enregistrer le cas</translation>
    </message>
    <message>
        <source>Save the plan: labels, meshes, trajectory and parameters</source>
        <translation>Enregistrer le plan : étiquettes, maillages, trajectoire et paramètres</translation>
    </message>
    <message>
        <source>Save case &amp;as…</source>
        <translation>Enregistrer le cas &amp;sous…</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>&amp;Annuler</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>&amp;Rétablir</translation>
    </message>
    <message>
        <source>Open &amp;recent</source>
        <translation>Ouvrir un fichier &amp;récent</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>&amp;Édition</translation>
    </message>
    <message>
        <source>&amp;Language</source>
        <translation>&amp;Langue</translation>
    </message>
    <message>
        <source>System</source>
        <translation>Système</translation>
    </message>
    <message>
        <source>Go to this step</source>
        <translation>Aller à cette étape</translation>
    </message>
    <message>
        <source>One click: the foam block, the thread&apos;s centerline, the markers and the obstacles (Ctrl+G)</source>
        <translation>En un clic : le bloc de mousse, la ligne centrale du fil, les marqueurs et les obstacles (Ctrl+G)</translation>
    </message>
    <message>
        <source>Needs the CT: this case&apos;s image was not found</source>
        <translation>Nécessite le scanner : l&apos;image de ce cas est introuvable</translation>
    </message>
    <message>
        <source>No thread was found in the segmentation</source>
        <translation>La segmentation n&apos;a trouvé aucun fil</translation>
    </message>
    <message>
        <source>Control points along the segmented thread&apos;s centerline, one every 10 mm (Ctrl+T)</source>
        <translation>Points de contrôle le long de la ligne centrale du fil segmenté, un tous les 10 mm (Ctrl+T)</translation>
    </message>
    <message>
        <source>untitled</source>
        <translation>sans titre</translation>
    </message>
    <message>
        <source>%1%2 — NeedleSteer</source>
        <translation>%1%2 — NeedleSteer</translation>
    </message>
    <message>
        <source>min dihedral (°)</source>
        <translation>dièdre min. (°)</translation>
    </message>
    <message>
        <source>Error: see the message above the panel.</source>
        <translation>Erreur : voir le message au-dessus du panneau.</translation>
    </message>
    <message>
        <source>Demo case: foam 120 × 60 × 10 mm, thread 80 mm, 25 markers, one obstacle; trajectory from the thread.</source>
        <translation>Cas de démonstration : mousse 120 × 60 × 10 mm, fil de 80 mm, 25 marqueurs, un obstacle ; trajectoire issue du fil.</translation>
    </message>
    <message>
        <source>Busy: wait for the running task or cancel it.</source>
        <translation>Occupé : attendez la fin de la tâche en cours ou annulez-la.</translation>
    </message>
    <message>
        <source>No thread was found in the segmentation: place the points by hand.</source>
        <translation>La segmentation n&apos;a trouvé aucun fil : placez les points à la main.</translation>
    </message>
    <message>
        <source>Trajectory from the thread</source>
        <translation>Trajectoire issue du fil</translation>
    </message>
    <message>
        <source>The dry run cannot be cancelled yet</source>
        <translation>L&apos;essai à blanc ne peut pas encore être annulé</translation>
    </message>
    <message>
        <source>Open a CT image</source>
        <translation>Ouvrir une image de scanner</translation>
    </message>
    <message>
        <source>Images (*.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz *.dcm);;All files (*)</source>
        <translation>Images (*.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz *.dcm);;Tous les fichiers (*)</translation>
    </message>
    <message>
        <source>Open a DICOM folder</source>
        <translation>Ouvrir un dossier DICOM</translation>
    </message>
    <message>
        <source>Open a case: choose its case.json</source>
        <translation>Ouvrir un cas : choisissez son case.json</translation>
    </message>
    <message>
        <source>NeedleSteer case (case.json)</source>
        <translation>Cas NeedleSteer (case.json)</translation>
    </message>
    <message>
        <source>Save the case</source>
        <translation>Enregistrer le cas</translation>
    </message>
    <message>
        <source>NeedleSteer case folder (*.nscase)</source>
        <translation>Dossier de cas NeedleSteer (*.nscase)</translation>
    </message>
    <message>
        <source>The case was not saved: %1</source>
        <translation>Le cas n&apos;a pas été enregistré : %1</translation>
    </message>
    <message>
        <source>Saved %1.</source>
        <translation>%1 enregistré.</translation>
    </message>
    <message>
        <source>Busy: wait for the running task or cancel it, then open the case.</source>
        <translation>Occupé : attendez la fin de la tâche en cours ou annulez-la, puis ouvrez le cas.</translation>
    </message>
    <message>
        <source>The case was not opened: %1</source>
        <translation>Le cas n&apos;a pas été ouvert : %1</translation>
    </message>
    <message>
        <source>Restore the unsaved case?</source>
        <translation>Restaurer le cas non enregistré ?</translation>
    </message>
    <message>
        <source>NeedleSteer ended without saving the last case (%1). Restore it from the autosave?</source>
        <translation>NeedleSteer s&apos;est arrêté sans enregistrer le dernier cas (%1). Le restaurer depuis l&apos;enregistrement automatique ?</translation>
    </message>
    <message>
        <source>never saved</source>
        <translation>jamais enregistré</translation>
    </message>
    <message>
        <source>Restored from the autosave; save it to keep it.</source>
        <translation>Restauré depuis l&apos;enregistrement automatique ; enregistrez-le pour le conserver.</translation>
    </message>
    <message>
        <source>The language changes when NeedleSteer starts again.</source>
        <translation>La langue change au prochain démarrage de NeedleSteer.</translation>
    </message>
    <message>
        <source>Save the case?</source>
        <translation>Enregistrer le cas ?</translation>
    </message>
    <message>
        <source>The case has changes that are not saved.</source>
        <translation>Le cas comporte des modifications non enregistrées.</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::MeshPanel</name>
    <message>
        <source>Box: structured, the paper&apos;s mesh</source>
        <translation>Boîte : structuré, le maillage de l&apos;article</translation>
    </message>
    <message>
        <source>CGAL: from the labels</source>
        <translation>CGAL : à partir des étiquettes</translation>
    </message>
    <message>
        <source>The box mesher splits the foam&apos;s bounds into hexahedra of 6 tetrahedra; CGAL meshes the labelled tissue</source>
        <translation>Le mailleur boîte découpe l&apos;encombrement de la mousse en hexaèdres de 6 tétraèdres ; CGAL maille le tissu étiqueté</translation>
    </message>
    <message>
        <source>Mesher</source>
        <translation>Mailleur</translation>
    </message>
    <message>
        <source>The element count CGAL aims at</source>
        <translation>Le nombre d&apos;éléments visé par CGAL</translation>
    </message>
    <message>
        <source>Target elements</source>
        <translation>Éléments visés</translation>
    </message>
    <message>
        <source>Hexahedra along x, y and z (6 tetrahedra each); 24 × 6 × 3 gives the paper&apos;s 2592</source>
        <translation>Hexaèdres selon x, y et z (6 tétraèdres chacun) ; 24 × 6 × 3 donne les 2592 de l&apos;article</translation>
    </message>
    <message>
        <source>Box cells</source>
        <translation>Cellules de la boîte</translation>
    </message>
    <message>
        <source>Mesh the tissue</source>
        <translation>Mailler le tissu</translation>
    </message>
    <message>
        <source>Tetrahedra, the tissue&apos;s surface, and the hand-over to the simulation (Ctrl+M)</source>
        <translation>Tétraèdres, surface du tissu et transmission à la simulation (Ctrl+M)</translation>
    </message>
    <message>
        <source>Ctrl+M</source>
        <translation>Ctrl+M</translation>
    </message>
    <message>
        <source>Colour the 3D mesh by quality (smallest dihedral angle)</source>
        <translation>Colorer le maillage 3D selon la qualité (plus petit angle dièdre)</translation>
    </message>
    <message>
        <source>angles</source>
        <translation>angles</translation>
    </message>
    <message>
        <source>Dihedral angles (all 6 of every element)</source>
        <translation>Angles dièdres (les 6 de chaque élément)</translation>
    </message>
    <message>
        <source>degrees (bin start)</source>
        <translation>degrés (début de classe)</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1 tetrahedra&lt;/b&gt; on %2 nodes, %3 mm³&lt;br&gt;dihedral angles %4° … %5°&lt;br&gt;radius-edge ratio %6 … %7 (mean %8; regular: 0.61)</source>
        <translation>&lt;b&gt;%1 tétraèdres&lt;/b&gt; sur %2 nœuds, %3 mm³&lt;br&gt;angles dièdres %4° … %5°&lt;br&gt;rapport rayon/arête %6 … %7 (moyenne %8 ; régulier : 0,61)</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::PlanPanel</name>
    <message>
        <source>Trajectory from the thread</source>
        <translation>Trajectoire issue du fil</translation>
    </message>
    <message>
        <source>Control points along the segmented thread&apos;s centerline, one every 10 mm (Ctrl+T)</source>
        <translation>Points de contrôle le long de la ligne centrale du fil segmenté, un tous les 10 mm (Ctrl+T)</translation>
    </message>
    <message>
        <source>Ctrl+T</source>
        <translation>Ctrl+T</translation>
    </message>
    <message>
        <source>Place points</source>
        <translation>Placer des points</translation>
    </message>
    <message>
        <source>Click in a slice view to add a point (near the path: inserted); drag points to move them (P)</source>
        <translation>Cliquez dans une vue en coupe pour ajouter un point (près du trajet : inséré) ; faites glisser les points pour les déplacer (P)</translation>
    </message>
    <message>
        <source>P</source>
        <translation>P</translation>
    </message>
    <message>
        <source>Delete point</source>
        <translation>Supprimer le point</translation>
    </message>
    <message>
        <source>Delete the selected control point (Del)</source>
        <translation>Supprimer le point de contrôle sélectionné (Suppr)</translation>
    </message>
    <message>
        <source>Clear</source>
        <translation>Effacer</translation>
    </message>
    <message>
        <source>Remove every control point (undoable)</source>
        <translation>Retirer tous les points de contrôle (annulable)</translation>
    </message>
    <message>
        <source>Point</source>
        <translation>Point</translation>
    </message>
    <message>
        <source>x (mm)</source>
        <translation>x (mm)</translation>
    </message>
    <message>
        <source>y (mm)</source>
        <translation>y (mm)</translation>
    </message>
    <message>
        <source>z (mm)</source>
        <translation>z (mm)</translation>
    </message>
    <message>
        <source>Along the path</source>
        <translation>Le long du trajet</translation>
    </message>
    <message>
        <source>The position the in-plane and needle&apos;s-eye views show</source>
        <translation>La position que montrent la vue dans le plan et la vue de l&apos;aiguille</translation>
    </message>
    <message>
        <source>%1 mm</source>
        <translation>%1 mm</translation>
    </message>
    <message>
        <source>Dry run</source>
        <translation>Essai à blanc</translation>
    </message>
    <message>
        <source>Simulate the closed-loop insertion of this plan (inverse controller and an independent plant) before any robot moves (Ctrl+R)</source>
        <translation>Simuler l&apos;insertion en boucle fermée de ce plan (contrôleur inverse et système indépendant) avant tout mouvement du robot (Ctrl+R)</translation>
    </message>
    <message>
        <source>Ctrl+R</source>
        <translation>Ctrl+R</translation>
    </message>
    <message>
        <source>entry</source>
        <translation>entrée</translation>
    </message>
    <message>
        <source>target</source>
        <translation>cible</translation>
    </message>
    <message>
        <source>No trajectory yet: take it from the thread, or place at least two points.</source>
        <translation>Pas encore de trajectoire : prenez-la du fil, ou placez au moins deux points.</translation>
    </message>
    <message>
        <source>Needs a trajectory of at least two points</source>
        <translation>Nécessite une trajectoire d&apos;au moins deux points</translation>
    </message>
    <message>
        <source>no obstacle</source>
        <translation>pas d&apos;obstacle</translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#c00&apos;&gt;%1 mm: through obstacle %2&lt;/span&gt;</source>
        <translation>&lt;span style=&apos;color:#c00&apos;&gt;%1 mm : traverse l&apos;obstacle %2&lt;/span&gt;</translation>
    </message>
    <message>
        <source>%1 mm (obstacle %2, %3 mm along the path)</source>
        <translation>%1 mm (obstacle %2, à %3 mm le long du trajet)</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;span style=&apos;color:#c00&apos;&gt;%1 curve points lie outside the mesh&lt;/span&gt;</source>
        <translation>&lt;br&gt;&lt;span style=&apos;color:#c00&apos;&gt;%1 points de la courbe sont hors du maillage&lt;/span&gt;</translation>
    </message>
    <message>
        <source>Length &lt;b&gt;%1 mm&lt;/b&gt;; largest curvature &lt;b&gt;%2 1/mm&lt;/b&gt; (radius %3 mm); clearance %4%5</source>
        <translation>Longueur &lt;b&gt;%1 mm&lt;/b&gt; ; plus forte courbure &lt;b&gt;%2 1/mm&lt;/b&gt; (rayon %3 mm) ; marge %4%5</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::ResliceView</name>
    <message>
        <source>In-plane</source>
        <translation>Dans le plan</translation>
    </message>
    <message>
        <source>Needle&apos;s eye</source>
        <translation>Vue de l&apos;aiguille</translation>
    </message>
    <message>
        <source>%1: no trajectory</source>
        <translation>%1 : pas de trajectoire</translation>
    </message>
    <message>
        <source>%1  %2 / %3 mm</source>
        <translation>%1  %2 / %3 mm</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::SceneView</name>
    <message>
        <source>min dihedral (°)</source>
        <translation>dièdre min. (°)</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::SegmentPanel</name>
    <message>
        <source>&lt;b&gt;Thresholds&lt;/b&gt; (HU) — the overlay previews them</source>
        <translation>&lt;b&gt;Seuils&lt;/b&gt; (UH) — la superposition les prévisualise</translation>
    </message>
    <message>
        <source>Air / foam</source>
        <translation>Air / mousse</translation>
    </message>
    <message>
        <source>Voxels above this are foam (air −1000, soft foams −950…−800)</source>
        <translation>Les voxels au-dessus sont de la mousse (air −1000, mousses souples −950…−800)</translation>
    </message>
    <message>
        <source>Obstacle from</source>
        <translation>Obstacle à partir de</translation>
    </message>
    <message>
        <source>Voxels between this and the bright threshold, inside the foam, are obstacles</source>
        <translation>Les voxels entre cette valeur et le seuil brillant, dans la mousse, sont des obstacles</translation>
    </message>
    <message>
        <source>Bright (thread, markers)</source>
        <translation>Brillant (fil, marqueurs)</translation>
    </message>
    <message>
        <source>Voxels above this are metal or ceramic: the thread and the markers</source>
        <translation>Les voxels au-dessus sont du métal ou de la céramique : le fil et les marqueurs</translation>
    </message>
    <message>
        <source>Overlay opacity (%)</source>
        <translation>Opacité de la superposition (%)</translation>
    </message>
    <message>
        <source>How strongly the labels cover the CT in the slice views</source>
        <translation>À quel point les étiquettes couvrent le scanner dans les vues en coupe</translation>
    </message>
    <message>
        <source>Segment foam, thread and markers</source>
        <translation>Segmenter la mousse, le fil et les marqueurs</translation>
    </message>
    <message>
        <source>One click: the foam block, the thread&apos;s centerline, the markers and the obstacles (Ctrl+G)</source>
        <translation>En un clic : le bloc de mousse, la ligne centrale du fil, les marqueurs et les obstacles (Ctrl+G)</translation>
    </message>
    <message>
        <source>Ctrl+G</source>
        <translation>Ctrl+G</translation>
    </message>
    <message>
        <source>Result</source>
        <translation>Résultat</translation>
    </message>
    <message>
        <source>Value</source>
        <translation>Valeur</translation>
    </message>
    <message>
        <source>Foam</source>
        <translation>Mousse</translation>
    </message>
    <message>
        <source>%1 mm³</source>
        <translation>%1 mm³</translation>
    </message>
    <message>
        <source>Size</source>
        <translation>Taille</translation>
    </message>
    <message>
        <source>%1 × %2 × %3 mm</source>
        <translation>%1 × %2 × %3 mm</translation>
    </message>
    <message>
        <source>Mean density</source>
        <translation>Densité moyenne</translation>
    </message>
    <message>
        <source>%1 HU</source>
        <translation>%1 UH</translation>
    </message>
    <message>
        <source>Thread</source>
        <translation>Fil</translation>
    </message>
    <message>
        <source>not found</source>
        <translation>introuvable</translation>
    </message>
    <message>
        <source>%1 mm</source>
        <translation>%1 mm</translation>
    </message>
    <message>
        <source>Centerline points</source>
        <translation>Points de la ligne centrale</translation>
    </message>
    <message>
        <source>Markers</source>
        <translation>Marqueurs</translation>
    </message>
    <message>
        <source>Mean volume</source>
        <translation>Volume moyen</translation>
    </message>
    <message>
        <source>Obstacles</source>
        <translation>Obstacles</translation>
    </message>
    <message>
        <source>Obstacle %1</source>
        <translation>Obstacle %1</translation>
    </message>
    <message>
        <source>r %1 mm at (%2, %3) mm</source>
        <translation>r %1 mm en (%2, %3) mm</translation>
    </message>
    <message>
        <source>Warning</source>
        <translation>Avertissement</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::SliceView</name>
    <message>
        <source>Axial</source>
        <translation>Axiale</translation>
    </message>
    <message>
        <source>Coronal</source>
        <translation>Coronale</translation>
    </message>
    <message>
        <source>Sagittal</source>
        <translation>Sagittale</translation>
    </message>
    <message>
        <source>%1: no image</source>
        <translation>%1 : pas d’image</translation>
    </message>
    <message>
        <source>%1  %2/%3  %4 = %5 mm  W %6 L %7</source>
        <translation>%1  %2/%3  %4 = %5 mm  F %6 N %7</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::TrajectoryCommand</name>
    <message>
        <source>Add point</source>
        <translation>Ajouter un point</translation>
    </message>
    <message>
        <source>Insert point</source>
        <translation>Insérer un point</translation>
    </message>
    <message>
        <source>Move point</source>
        <translation>Déplacer le point</translation>
    </message>
    <message>
        <source>Delete point</source>
        <translation>Supprimer le point</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::Workflow</name>
    <message>
        <source>1  Import</source>
        <translation>1  Importer</translation>
    </message>
    <message>
        <source>2  Segment</source>
        <translation>2  Segmenter</translation>
    </message>
    <message>
        <source>3  Mesh</source>
        <translation>3  Mailler</translation>
    </message>
    <message>
        <source>4  Plan</source>
        <translation>4  Planifier</translation>
    </message>
    <message>
        <source>5  Guide</source>
        <translation>5  Guider</translation>
    </message>
    <message>
        <source>6  Replay</source>
        <translation>6  Relire</translation>
    </message>
    <message>
        <source>Needs an image: import a CT first (step 1).</source>
        <translation>Nécessite une image : importez d&apos;abord un scanner (étape 1).</translation>
    </message>
    <message>
        <source>Needs a segmentation: segment the foam first (step 2).</source>
        <translation>Nécessite une segmentation : segmentez d&apos;abord la mousse (étape 2).</translation>
    </message>
    <message>
        <source>Needs a tissue mesh: mesh the segmentation first (step 3).</source>
        <translation>Nécessite un maillage du tissu : maillez d&apos;abord la segmentation (étape 3).</translation>
    </message>
    <message>
        <source>Not available yet: guidance and replay come with issue #7.</source>
        <translation>Pas encore disponible : le guidage et la relecture arrivent avec le ticket n° 7.</translation>
    </message>
    <message>
        <source>Next: import a CT (File → Open image or folder), or File → Open demo case.</source>
        <translation>Ensuite : importez un scanner (Fichier → Ouvrir une image ou un dossier), ou Fichier → Ouvrir le cas de démonstration.</translation>
    </message>
    <message>
        <source>Next: segment the foam, thread and markers (step 2).</source>
        <translation>Ensuite : segmentez la mousse, le fil et les marqueurs (étape 2).</translation>
    </message>
    <message>
        <source>Next: mesh the tissue (step 3).</source>
        <translation>Ensuite : maillez le tissu (étape 3).</translation>
    </message>
    <message>
        <source>Next: plan the trajectory: from the thread, or place points in the slices (step 4).</source>
        <translation>Ensuite : planifiez la trajectoire, à partir du fil ou en plaçant des points dans les coupes (étape 4).</translation>
    </message>
    <message>
        <source>Plan ready: check its clearance, run a dry run, and save the case.</source>
        <translation>Plan prêt : vérifiez sa marge, lancez un essai à blanc et enregistrez le cas.</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::WorkflowController</name>
    <message>
        <source>Dry run cancelled after %1 commands.</source>
        <translation>Essai à blanc annulé après %1 commandes.</translation>
    </message>
    <message>
        <source>Generating the demo phantom…</source>
        <translation>Génération du fantôme de démonstration…</translation>
    </message>
    <message>
        <source>Demo phantom</source>
        <translation>Fantôme de démonstration</translation>
    </message>
    <message>
        <source>&lt;b&gt;Demo phantom&lt;/b&gt;: %1 × %2 × %3 voxels of %4 mm, generated.</source>
        <translation>&lt;b&gt;Fantôme de démonstration&lt;/b&gt; : %1 × %2 × %3 voxels de %4 mm, généré.</translation>
    </message>
    <message>
        <source>Importing %1…</source>
        <translation>Importation de %1…</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; (%2): %3 × %4 × %5 voxels, spacing %6 × %7 × %8 mm%9</source>
        <translation>&lt;b&gt;%1&lt;/b&gt; (%2) : %3 × %4 × %5 voxels, espacement %6 × %7 × %8 mm%9</translation>
    </message>
    <message>
        <source>&lt;br&gt;Warnings:&lt;ul&gt;%1&lt;/ul&gt;</source>
        <translation>&lt;br&gt;Avertissements :&lt;ul&gt;%1&lt;/ul&gt;</translation>
    </message>
    <message>
        <source>Looking for DICOM series in %1…</source>
        <translation>Recherche des séries DICOM dans %1…</translation>
    </message>
    <message>
        <source>%1: no DICOM image series (%2 files examined, %3 not DICOM).</source>
        <translation>%1 : aucune série d&apos;images DICOM (%2 fichiers examinés, %3 non DICOM).</translation>
    </message>
    <message numerus="yes">
        <source>%n series found: choose one and import it.</source>
        <translation>
            <numerusform>%n série trouvée : choisissez-la et importez-la.</numerusform>
            <numerusform>%n séries trouvées : choisissez-en une et importez-la.</numerusform>
        </translation>
    </message>
    <message>
        <source>Segmentation needs the CT image: import one first.</source>
        <translation>La segmentation a besoin du scanner : importez-en un d&apos;abord.</translation>
    </message>
    <message>
        <source>Segmenting…</source>
        <translation>Segmentation…</translation>
    </message>
    <message>
        <source>Segmentation failed: %1</source>
        <translation>La segmentation a échoué : %1</translation>
    </message>
    <message>
        <source>Segmented: %1 markers, thread %2, %3 obstacle(s).</source>
        <translation>Segmenté : %1 marqueurs, fil %2, %3 obstacle(s).</translation>
    </message>
    <message>
        <source>not found</source>
        <translation>introuvable</translation>
    </message>
    <message>
        <source>found</source>
        <translation>trouvé</translation>
    </message>
    <message>
        <source>Meshing needs a segmentation: segment the image first.</source>
        <translation>Le maillage a besoin d&apos;une segmentation : segmentez d&apos;abord l&apos;image.</translation>
    </message>
    <message>
        <source>Meshing…</source>
        <translation>Maillage…</translation>
    </message>
    <message>
        <source>Meshing failed: %1</source>
        <translation>Le maillage a échoué : %1</translation>
    </message>
    <message>
        <source>the labels hold no foam</source>
        <translation>les étiquettes ne contiennent pas de mousse</translation>
    </message>
    <message>
        <source>Dry run: %1</source>
        <translation>Essai à blanc : %1</translation>
    </message>
    <message>
        <source>Running the closed loop…</source>
        <translation>Boucle fermée en cours…</translation>
    </message>
    <message>
        <source>Dry run: closed-loop insertion…</source>
        <translation>Essai à blanc : insertion en boucle fermée…</translation>
    </message>
    <message>
        <source>Dry run failed: %1</source>
        <translation>L&apos;essai à blanc a échoué : %1</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; after %2 commands. Predicted tip error: mean %3 mm, max %4 mm; depth %5 mm; closest approach to the obstacle %6 mm.</source>
        <translation>&lt;b&gt;%1&lt;/b&gt; après %2 commandes. Erreur prédite de la pointe : moyenne %3 mm, max. %4 mm ; profondeur %5 mm ; plus courte distance à l&apos;obstacle %6 mm.</translation>
    </message>
    <message>
        <source>Target reachable</source>
        <translation>Cible atteignable</translation>
    </message>
    <message>
        <source>Target not reached (%1)</source>
        <translation>Cible non atteinte (%1)</translation>
    </message>
    <message>
        <source>The case&apos;s image %1 was not found: the slice views show the labels only.</source>
        <translation>L&apos;image du cas %1 est introuvable : les vues en coupe ne montrent que les étiquettes.</translation>
    </message>
    <message>
        <source>Loading the case&apos;s image…</source>
        <translation>Chargement de l&apos;image du cas…</translation>
    </message>
    <message>
        <source>The case&apos;s image could not be read: %1</source>
        <translation>L&apos;image du cas n&apos;a pas pu être lue : %1</translation>
    </message>
    <message>
        <source>The image found for this case has another geometry than the one it was planned on; not used.</source>
        <translation>L&apos;image trouvée pour ce cas n&apos;a pas la géométrie de celle sur laquelle il a été planifié ; elle n&apos;est pas utilisée.</translation>
    </message>
</context>
</TS>
