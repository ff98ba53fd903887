<?xml version='1.0' encoding='ISO-8859-1'?>
<?xml-stylesheet type='text/xsl' href='image_metadata_stylesheet.xsl'?>
<dataset>
<name>Training faces</name>
<comment>These are images from the PASCAL VOC 2011 dataset.
   The face landmarks are from dlib's shape_predictor_68_face_landmarks.dat
   landmarking model.  The model uses the 68 landmark scheme used by the iBUG
   300-W dataset.</comment>
<images>
  <image file='2008_001009.jpg' width='360' height='480'>
    <box top='79' left='145' width='76' height='76'>
      <part name='00' x='145' y='115'/>
      <part name='01' x='148' y='124'/>
      <part name='02' x='151' y='133'/>
      <part name='03' x='154' y='141'/>
      <part name='04' x='160' y='148'/>
      <part name='05' x='167' y='154'/>
      <part name='06' x='174' y='159'/>
      <part name='07' x='183' y='163'/>
      <part name='08' x='191' y='163'/>
      <part name='09' x='199' y='161'/>
      <part name='10' x='205' y='154'/>
      <part name='11' x='210' y='147'/>
      <part name='12' x='214' y='139'/>
      <part name='13' x='216' y='130'/>
      <part name='14' x='216' y='120'/>
      <part name='15' x='215' y='111'/>
      <part name='16' x='214' y='102'/>
      <part name='17' x='152' y='104'/>
      <part name='18' x='155' y='99'/>
      <part name='19' x='161' y='95'/>
      <part name='20' x='167' y='95'/>
      <part name='21' x='173' y='96'/>
      <part name='22' x='186' y='94'/>
      <part name='23' x='190' y='90'/>
      <part name='24' x='196' y='89'/>
      <part name='25' x='201' y='90'/>
      <part name='26' x='206' y='94'/>
      <part name='27' x='181' y='102'/>
      <part name='28' x='182' y='107'/>
      <part name='29' x='184' y='111'/>
      <part name='30' x='185' y='116'/>
      <part name='31' x='179' y='122'/>
      <part name='32' x='182' y='123'/>
      <part name='33' x='186' y='123'/>
      <part name='34' x='189' y='121'/>
      <part name='35' x='192' y='119'/>
      <part name='36' x='161' y='108'/>
      <part name='37' x='164' y='105'/>
      <part name='38' x='168' y='104'/>
      <part name='39' x='172' y='106'/>
      <part name='40' x='169' y='107'/>
      <part name='41' x='165' y='108'/>
      <part name='42' x='190' y='103'/>
      <part name='43' x='193' y='100'/>
      <part name='44' x='197' y='99'/>
      <part name='45' x='201' y='100'/>
      <part name='46' x='198' y='102'/>
      <part name='47' x='194' y='103'/>
      <part name='48' x='171' y='138'/>
      <part name='49' x='176' y='132'/>
      <part name='50' x='182' y='129'/>
      <part name='51' x='187' y='129'/>
      <part name='52' x='191' y='127'/>
      <part name='53' x='197' y='128'/>
      <part name='54' x='202' y='133'/>
      <part name='55' x='199' y='144'/>
      <part name='56' x='193' y='148'/>
      <part name='57' x='189' y='149'/>
      <part name='58' x='184' y='150'/>
      <part name='59' x='177' y='147'/>
      <part name='60' x='174' y='138'/>
      <part name='61' x='183' y='131'/>
      <part name='62' x='187' y='131'/>
      <part name='63' x='191' y='130'/>
      <part name='64' x='199' y='134'/>
      <part name='65' x='192' y='143'/>
      <part name='66' x='188' y='144'/>
      <part name='67' x='183' y='145'/>
    </box>
    <box top='214' left='125' width='90' height='91'>
      <part name='00' x='133' y='248'/>
      <part name='01' x='134' y='257'/>
      <part name='02' x='137' y='267'/>
      <part name='03' x='140' y='277'/>
      <part name='04' x='145' y='286'/>
      <part name='05' x='152' y='294'/>
      <part name='06' x='159' y='300'/>
      <part name='07' x='168' y='305'/>
      <part name='08' x='178' y='305'/>
      <part name='09' x='189' y='302'/>
      <part name='10' x='198' y='296'/>
      <part name='11' x='207' y='289'/>
      <part name='12' x='213' y='280'/>
      <part name='13' x='216' y='269'/>
      <part name='14' x='217' y='257'/>
      <part name='15' x='216' y='245'/>
      <part name='16' x='215' y='233'/>
      <part name='17' x='135' y='236'/>
      <part name='18' x='138' y='231'/>
      <part name='19' x='143' y='228'/>
      <part name='20' x='149' y='227'/>
      <part name='21' x='155' y='228'/>
      <part name='22' x='171' y='224'/>
      <part name='23' x='177' y='220'/>
      <part name='24' x='185' y='218'/>
      <part name='25' x='192' y='219'/>
      <part name='26' x='199' y='223'/>
      <part name='27' x='164' y='236'/>
      <part name='28' x='165' y='241'/>
      <part name='29' x='165' y='246'/>
      <part name='30' x='166' y='251'/>
      <part name='31' x='160' y='260'/>
      <part name='32' x='164' y='260'/>
      <part name='33' x='169' y='260'/>
      <part name='34' x='173' y='258'/>
      <part name='35' x='177' y='257'/>
      <part name='36' x='144' y='243'/>
      <part name='37' x='147' y='239'/>
      <part name='38' x='151' y='238'/>
      <part name='39' x='156' y='240'/>
      <part name='40' x='152' y='241'/>
      <part name='41' x='148' y='242'/>
      <part name='42' x='178' y='235'/>
      <part name='43' x='181' y='232'/>
      <part name='44' x='186' y='231'/>
      <part name='45' x='191' y='232'/>
      <part name='46' x='187' y='233'/>
      <part name='47' x='182' y='234'/>
      <part name='48' x='157' y='277'/>
      <part name='49' x='161' y='271'/>
      <part name='50' x='166' y='267'/>
      <part name='51' x='171' y='267'/>
      <part name='52' x='175' y='266'/>
      <part name='53' x='184' y='266'/>
      <part name='54' x='192' y='271'/>
      <part name='55' x='186' y='280'/>
      <part name='56' x='179' y='283'/>
      <part name='57' x='174' y='285'/>
      <part name='58' x='169' y='285'/>
      <part name='59' x='162' y='284'/>
      <part name='60' x='159' y='276'/>
      <part name='61' x='167' y='270'/>
      <part name='62' x='171' y='270'/>
      <part name='63' x='176' y='269'/>
      <part name='64' x='190' y='271'/>
      <part name='65' x='177' y='279'/>
      <part name='66' x='173' y='280'/>
      <part name='67' x='168' y='280'/>
    </box>
  </image>
</images>
</dataset>
